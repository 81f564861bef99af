pickline_test(pickline_scenegen_tests
  SOURCES
    determinism_test.cpp
    ground_truth_test.cpp
    stalk_stub_lines_test.cpp
    fixed_trig_test.cpp
    replay_output_test.cpp
    scene_file_test.cpp
    sensor_rig_test.cpp
    truth_vs_pixels_test.cpp
  LIBS pickline::scenegen pickline::replay GTest::gmock)
