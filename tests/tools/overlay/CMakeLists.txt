if(TARGET pickline::overlay)
  pickline_test(pickline_overlay_tests
    SOURCES overlay_test.cpp ../evaluate/replay_folder.cpp
    LIBS pickline::overlay pickline::evaluation pickline::image_io)
endif()
