# Replay folders written by tests (replay source, frame loop, end-to-end runs).
add_library(pickline_replay_fixture STATIC replay_fixture.cpp)
pickline_target_defaults(pickline_replay_fixture)
target_link_libraries(pickline_replay_fixture PUBLIC pickline::replay GTest::gtest)

pickline_test(pickline_replay_tests
  SOURCES replay_format_test.cpp replay_source_test.cpp
  LIBS pickline::replay pickline_replay_fixture nlohmann_json::nlohmann_json)
