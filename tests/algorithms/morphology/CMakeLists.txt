pickline_test(pickline_morphology_tests
  SOURCES hole_fill_test.cpp fruitless_twig_filter_test.cpp
  LIBS pickline::morphology pickline_skeleton_test_support)
