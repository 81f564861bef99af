pickline_test(pickline_controller_link_tests SOURCES controller_link_test.cpp target_encoding_test.cpp
              LIBS pickline::controller_link pickline::target_encoding)

# Independent readers of the CAN encoding: python-can reads the candump log and canmatrix decodes
# it against firmware/protocol/pickline.dbc; every field must match what was sent.
add_executable(pickline_can_log_sample can_log_sample.cpp)
pickline_target_defaults(pickline_can_log_sample)
target_link_libraries(pickline_can_log_sample PRIVATE pickline::controller_link pickline::target_encoding)
if(NOT CMAKE_CROSSCOMPILING)
  foreach(mode classic fd)
    add_test(NAME CanLogDbc.DecodedByPythonCanAndCanmatrix.${mode}
             COMMAND sh -c "$<TARGET_FILE:pickline_can_log_sample> ${mode} \"${TMPDIR_PICKLINE}/can-${mode}.log\" \"${TMPDIR_PICKLINE}/can-${mode}.json\" && /usr/bin/python3 tests/firmware/link/check_can_log.py firmware/protocol/pickline.dbc \"${TMPDIR_PICKLINE}/can-${mode}.log\" \"${TMPDIR_PICKLINE}/can-${mode}.json\""
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(CanLogDbc.DecodedByPythonCanAndCanmatrix.${mode} PROPERTIES
                         ENVIRONMENT "TMPDIR_PICKLINE=${CMAKE_CURRENT_BINARY_DIR}")
  endforeach()
endif()
