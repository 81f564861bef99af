if(TARGET pickline::evaluation)
  pickline_test(pickline_evaluation_tests
    SOURCES
      assignment_test.cpp
      close_shot_metrics_test.cpp
      replay_folder.cpp
      evaluate_cli_test.cpp
      fruit_metrics_test.cpp
      line_geometry_test.cpp
      line_metrics_test.cpp
      readers_test.cpp
      segmentation_metrics_test.cpp
      statistics_test.cpp
      timing_metrics_test.cpp
    LIBS pickline::evaluation pickline::image_io)
endif()
