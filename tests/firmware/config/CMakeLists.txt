pickline_test(pickline_config_tests
  SOURCES board_files_test.cpp describe_config_test.cpp load_config_test.cpp
          nearest_name_test.cpp parse_config_test.cpp parse_errors_test.cpp
          schema_reference_test.cpp section_binding_test.cpp validate_config_test.cpp
  LIBS pickline::config GTest::gmock)
