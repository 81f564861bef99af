pickline_test(pickline_protocol_tests SOURCES protocol_test.cpp LIBS pickline::protocol pickline::core)

# The controller side compiles the header as plain C99: prove it does, warnings as errors.
add_executable(pickline_protocol_c_test protocol_c_test.c)
set_target_properties(pickline_protocol_c_test PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
                      C_EXTENSIONS OFF)
target_compile_options(pickline_protocol_c_test PRIVATE -Wall -Wextra -Werror -Wpedantic -Wconversion)
target_link_libraries(pickline_protocol_c_test PRIVATE pickline::protocol)
add_test(NAME ProtocolC99.RoundTrip COMMAND pickline_protocol_c_test)

# The committed DBC is what the generator writes from the protocol's layout.
if(NOT CMAKE_CROSSCOMPILING)
  add_test(NAME ProtocolDbc.CommittedFileIsCurrent
           COMMAND sh -c "/usr/bin/python3 tools/protocol/make_dbc.py - | diff -u firmware/protocol/pickline.dbc -"
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endif()
