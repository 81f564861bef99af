pickline_test(pickline_scenegen_tests
  SOURCES
    close_view_test.cpp
    determinism_test.cpp
    ground_truth_test.cpp
    stalk_stub_lines_test.cpp
    fixed_trig_test.cpp
    replay_output_test.cpp
    scene_file_test.cpp
    sensor_rig_test.cpp
    truth_vs_pixels_test.cpp
  LIBS pickline::scenegen pickline::replay GTest::gmock)

# tools/scenegen/join_replay.py (Python standard library only).
add_test(NAME JoinReplay.JoinsRenumbersAndRefusesMismatches
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/join_replay_test.py ${PROJECT_SOURCE_DIR})
