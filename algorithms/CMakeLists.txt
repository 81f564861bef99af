# pickline::core: types every part shares (views, point cloud, camera model, targets, errors, arena).
add_library(pickline_core STATIC
  core/arena.cpp
  core/camera_model.cpp
  core/error.cpp
  core/labels.cpp
  core/point_cloud.cpp
  core/rigid_transform.cpp)
add_library(pickline::core ALIAS pickline_core)
pickline_target_defaults(pickline_core)
target_link_libraries(pickline_core PUBLIC Eigen3::Eigen)
