pickline_test(pickline_gmm_segmenter_tests
  SOURCES gmm_model_test.cpp gmm_segmenter_test.cpp
  LIBS pickline::gmm_segmenter)
