if(TARGET pickline::handeye)
  pickline_test(pickline_handeye_tests
    SOURCES
      capture_set_test.cpp
      config_writer_test.cpp
      hand_eye_solvers_test.cpp
      handeye_cli_test.cpp
      pose_math_test.cpp
    LIBS pickline::handeye pickline::config pickline::image_io)
endif()
