pickline_test(pickline_app_tests
  SOURCES command_line_test.cpp frame_loop_test.cpp inspect_profile_test.cpp profile_registry_test.cpp
          citrus_fruit_profile_test.cpp litchi_branch_settings_test.cpp bunch_survey_profile_test.cpp stem_close_profile_test.cpp
          fault_injection_test.cpp loop_control_test.cpp spsc_queue_test.cpp stage_profiler_test.cpp
          startup_hold_test.cpp targets_json_test.cpp
  LIBS pickline::app pickline_replay_fixture)
