pickline_test(pickline_fitting_tests
  SOURCES jacobi_eigen_test.cpp pca_line_test.cpp sphere_fit_test.cpp ransac_segments_test.cpp
  LIBS pickline::fitting)
