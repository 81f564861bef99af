pickline_test(pickline_detection_tests
  SOURCES yolo_decoder_test.cpp box_centres_test.cpp
  LIBS pickline::detection pickline::dnn_model GTest::gmock)
pickline_test(pickline_detection_dnn_tests
  SOURCES dnn_detector_test.cpp
  LIBS pickline::detection_dnn pickline_replay_fixture GTest::gmock)
# The committed demo detector on far views rendered in the test (the scene generator's library).
pickline_test(pickline_demo_detector_tests
  SOURCES demo_detector_test.cpp
  LIBS pickline::detection_dnn pickline::scenegen GTest::gtest)
