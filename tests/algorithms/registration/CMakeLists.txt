pickline_test(pickline_registration_tests
  SOURCES depth_registration_test.cpp mask_points_test.cpp colour_grid_registration_test.cpp
    skeleton_points_test.cpp
  LIBS pickline::registration)
