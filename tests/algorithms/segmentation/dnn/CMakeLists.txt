pickline_test(pickline_segmentation_dnn_tests
  SOURCES model_card_test.cpp colour_resampler_test.cpp dnn_segmenter_test.cpp
  LIBS pickline::segmentation_dnn pickline::image_io pickline_replay_fixture GTest::gmock)
