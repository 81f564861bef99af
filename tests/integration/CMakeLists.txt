# End-to-end: the built `pickline` executable on small replay folders the tests write. Under a
# cross build the executable runs through the same emulator as the tests themselves.
pickline_test(pickline_integration_tests
  SOURCES pickline_run_test.cpp
  LIBS pickline_replay_fixture pickline::protocol nlohmann_json::nlohmann_json)
add_dependencies(pickline_integration_tests pickline)
set(PICKLINE_RUN_EMULATOR "")
if(CMAKE_CROSSCOMPILING_EMULATOR)
  list(JOIN CMAKE_CROSSCOMPILING_EMULATOR "|" PICKLINE_RUN_EMULATOR)  # split again by the test
endif()
target_compile_definitions(pickline_integration_tests PRIVATE
  PICKLINE_EXECUTABLE="$<TARGET_FILE:pickline>"
  PICKLINE_EMULATOR="${PICKLINE_RUN_EMULATOR}")
if(LIBCAMERA_FOUND)
  target_compile_definitions(pickline_integration_tests PRIVATE PICKLINE_HAVE_LIBCAMERA=1)
endif()
