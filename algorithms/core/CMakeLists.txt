# pickline::core: types every part shares (views, point cloud, camera model, targets, errors, arena).
add_library(pickline_core STATIC
  arena.cpp
  camera_model.cpp
  error.cpp
  labels.cpp
  point_cloud.cpp
  rigid_transform.cpp
  sha256.cpp
  toml_text.cpp)
add_library(pickline::core ALIAS pickline_core)
pickline_target_defaults(pickline_core)
target_link_libraries(pickline_core PUBLIC Eigen3::Eigen)
