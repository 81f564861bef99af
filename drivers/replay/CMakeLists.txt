# pickline::replay: the replay folder (REPLAY-FORMAT.md) as a camera source, and the manifest /
# calibration readers and writers the scene generator and evaluator share.
add_library(pickline_replay STATIC replay_format.cpp replay_source.cpp)
add_library(pickline::replay ALIAS pickline_replay)
pickline_target_defaults(pickline_replay)
target_link_libraries(pickline_replay PUBLIC pickline::camera pickline::image_io pickline::core
                      PRIVATE nlohmann_json::nlohmann_json)
