pickline_test(pickline_pipelines_tests SOURCES litchi_branch_pipeline_test.cpp LIBS pickline::litchi_branch)
pickline_test(pickline_citrus_fruit_tests SOURCES citrus_fruit_pipeline_test.cpp LIBS pickline::citrus_fruit)

# Host harness that scores the pipeline on replay folders (truth labels in, targets JSON lines out);
# run by hand with pickline-evaluate, not by ctest.
add_executable(pickline-litchi-branch-replay litchi_branch_replay.cpp)
pickline_target_defaults(pickline-litchi-branch-replay)
target_link_libraries(pickline-litchi-branch-replay PRIVATE pickline::litchi_branch pickline::replay
                      pickline::image_io nlohmann_json::nlohmann_json)
