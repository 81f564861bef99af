# pickline::registration: depth to colour registration (litchi paper eq. 1-2) and mask points (eq. 3).
add_library(pickline_registration STATIC
  colour_grid_registration.cpp
  depth_registration.cpp
  mask_points.cpp
  skeleton_points.cpp)
add_library(pickline::registration ALIAS pickline_registration)
pickline_target_defaults(pickline_registration)
target_link_libraries(pickline_registration PUBLIC pickline::core)
