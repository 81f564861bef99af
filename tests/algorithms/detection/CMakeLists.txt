pickline_test(pickline_detection_tests
  SOURCES yolo_decoder_test.cpp box_centres_test.cpp
  LIBS pickline::detection pickline::dnn_model GTest::gmock)
pickline_test(pickline_detection_dnn_tests
  SOURCES dnn_detector_test.cpp
  LIBS pickline::detection_dnn pickline_replay_fixture GTest::gmock)
