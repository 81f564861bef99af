# pickline::app: the frame loop, profiles and start-up; the `pickline` executable on top.
# Profiles are one file each in profiles/ (picked up here) plus one line in profile_list.inc;
# a profile that uses an algorithm library adds it to target_link_libraries below.
find_package(Threads REQUIRED)
file(GLOB PICKLINE_APP_PROFILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/profiles/*.cpp)
# Segmenters likewise: one file each in segmenters/ plus one line in segmenter_list.inc.
file(GLOB PICKLINE_APP_SEGMENTERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/segmenters/*.cpp)
add_library(pickline_app STATIC
  camera_factory.cpp
  command_line.cpp
  frame_loop.cpp
  fault_injection.cpp
  frame_ring.cpp
  hand_eye.cpp
  loop_control.cpp
  pickline_app.cpp
  profile_registry.cpp
  profile_settings.cpp
  segmenter_registry.cpp
  startup_hold.cpp
  stage_profiler.cpp
  targets_json.cpp
  text_buffer.cpp
  ${PICKLINE_APP_PROFILES}
  ${PICKLINE_APP_SEGMENTERS})
add_library(pickline::app ALIAS pickline_app)
pickline_target_defaults(pickline_app)
target_link_libraries(pickline_app PUBLIC pickline::replay pickline::camera pickline::config pickline::core
                      pickline::litchi_branch pickline::guava_pose pickline::citrus_fruit pickline::bunch_survey pickline::stem_close
                      pickline::detection_dnn pickline::segmentation
                      pickline::gmm_segmenter pickline::segmentation_dnn pickline::controller_link pickline::target_encoding pickline::gpio pickline::watchdog
                      Threads::Threads)

add_executable(pickline main.cpp)
pickline_target_defaults(pickline)
target_link_libraries(pickline PRIVATE pickline::app)
