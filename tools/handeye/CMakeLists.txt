# pickline::handeye: eye-in-hand calibration (litchi long-close paper Sec. 2.2, 3.1) and its
# simulated capture sets; pickline-handeye is its command line. A host tool: it links OpenCV's
# calib3d and imgcodecs, which the firmware may not, and is left out where they are absent.
find_library(PICKLINE_OPENCV_calib3d_LIBRARY NAMES opencv_calib3d)
find_library(PICKLINE_OPENCV_imgcodecs_LIBRARY NAMES opencv_imgcodecs)
if(NOT PICKLINE_OPENCV_calib3d_LIBRARY OR NOT PICKLINE_OPENCV_imgcodecs_LIBRARY OR NOT TARGET pickline::scenegen)
  message(STATUS "pickline-handeye: OpenCV calib3d/imgcodecs or the scene generator missing, not built")
  return()
endif()

add_library(pickline_handeye STATIC
  board_detection.cpp
  capture_set.cpp
  checker_board.cpp
  config_writer.cpp
  corner_error.cpp
  hand_eye_solvers.cpp
  handeye_cli.cpp
  pose_math.cpp
  simulation.cpp)
add_library(pickline::handeye ALIAS pickline_handeye)
pickline_target_defaults(pickline_handeye)
target_compile_definitions(pickline_handeye PRIVATE TOML_EXCEPTIONS=0)
target_link_libraries(pickline_handeye
  PUBLIC pickline::core pickline::scenegen pickline::opencv ${PICKLINE_OPENCV_calib3d_LIBRARY}
         ${PICKLINE_OPENCV_imgcodecs_LIBRARY}
  PRIVATE pickline::image_io PkgConfig::TOMLPP)

add_executable(pickline-handeye main.cpp)
pickline_target_defaults(pickline-handeye)
target_link_libraries(pickline-handeye PRIVATE pickline::handeye)
