# pickline::scenegen: synthetic RGB-D scenes with exact ground truth, written as replay folders;
# pickline-scenegen is its command line.
add_library(pickline_scenegen STATIC
  background.cpp
  citrus_scene.cpp
  close_labels.cpp
  depth_faults.cpp
  fixed_trig.cpp
  frame_renderer.cpp
  ground_truth.cpp
  guava_scene.cpp
  lighting.cpp
  litchi_close_scene.cpp
  litchi_scene.cpp
  pca_line.cpp
  ray_caster.cpp
  replay_writer.cpp
  scene_builder.cpp
  scene_file.cpp
  scene_params.cpp
  sensor_rig.cpp
  truth_json.cpp)
add_library(pickline::scenegen ALIAS pickline_scenegen)
pickline_target_defaults(pickline_scenegen)
target_compile_definitions(pickline_scenegen PRIVATE TOML_EXCEPTIONS=0)
target_link_libraries(pickline_scenegen
  PUBLIC pickline::core pickline::image_io pickline::replay
  PRIVATE PkgConfig::TOMLPP nlohmann_json::nlohmann_json)

add_executable(pickline-scenegen main.cpp)
pickline_target_defaults(pickline-scenegen)
target_link_libraries(pickline-scenegen PRIVATE pickline::scenegen)
