pickline_test(pickline_pipelines_tests SOURCES litchi_branch_pipeline_test.cpp line_acceptance_test.cpp
              LIBS pickline::litchi_branch)
pickline_test(pickline_guava_pose_tests SOURCES guava_pose_pipeline_test.cpp LIBS pickline::guava_pose)
pickline_test(pickline_citrus_fruit_tests SOURCES citrus_fruit_pipeline_test.cpp citrus_features_test.cpp
              LIBS pickline::citrus_fruit)
# HOG against OpenCV's HOGDescriptor on the host where the objdetect module is installed
# (libopencv-objdetect-dev; the aarch64 build has no arm64 objdetect).
if(NOT CMAKE_CROSSCOMPILING)
  find_library(PICKLINE_OPENCV_objdetect_LIBRARY NAMES opencv_objdetect)
endif()
if(PICKLINE_OPENCV_objdetect_LIBRARY AND EXISTS ${PICKLINE_OPENCV_INCLUDE_DIR}/opencv2/objdetect.hpp)
  target_link_libraries(pickline_citrus_fruit_tests PRIVATE ${PICKLINE_OPENCV_objdetect_LIBRARY} pickline::opencv)
  target_compile_definitions(pickline_citrus_fruit_tests PRIVATE PICKLINE_HAVE_OPENCV_HOG=1)
endif()

# The two timing and scoring harnesses below are run by hand, not by ctest: not built in the
# sanitize build, where their times would mean nothing and their code has no test to run.
if(NOT PICKLINE_SANITIZE)
  # Host harness that scores the pipeline on replay folders (truth labels in, targets JSON lines out);
  # run by hand with pickline-evaluate, not by ctest.
  add_executable(pickline-litchi-branch-replay litchi_branch_replay.cpp)
  pickline_target_defaults(pickline-litchi-branch-replay)
  target_link_libraries(pickline-litchi-branch-replay PRIVATE pickline::litchi_branch pickline::replay
                        pickline::image_io nlohmann_json::nlohmann_json)

  # Host harness that times the guava pose pipeline after segmentation on replay folders (thread CPU
  # and wall time per frame); run by hand, not by ctest.
  add_executable(pickline-guava-pose-timing guava_pose_timing.cpp)
  pickline_target_defaults(pickline-guava-pose-timing)
  target_link_libraries(pickline-guava-pose-timing PRIVATE pickline::guava_pose pickline::replay
                        pickline::image_io)
endif()

pickline_test(pickline_bunch_survey_tests SOURCES bunch_boxes_test.cpp bunch_survey_pipeline_test.cpp
              LIBS pickline::bunch_survey)

pickline_test(pickline_stem_close_tests SOURCES stem_close_test.cpp LIBS pickline::stem_close)

# Time per close shot on a synthetic 1280x720 frame (Google Benchmark); run by hand, not by ctest.
find_package(benchmark QUIET)
if(benchmark_FOUND AND NOT PICKLINE_SANITIZE)
  add_executable(pickline_stem_close_bench stem_close_bench.cpp)
  pickline_target_defaults(pickline_stem_close_bench)
  target_link_libraries(pickline_stem_close_bench PRIVATE pickline::stem_close pickline::segmentation_dnn
                        benchmark::benchmark)
endif()
