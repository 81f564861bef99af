# Scenes and helpers shared by the skeleton and morphology tests and the benchmarks.
add_library(pickline_skeleton_test_support STATIC synthetic_twigs.cpp)
pickline_target_defaults(pickline_skeleton_test_support)
target_link_libraries(pickline_skeleton_test_support PUBLIC pickline::core)

pickline_test(pickline_skeleton_tests
  SOURCES zhang_suen_test.cpp zhang_suen_bitplane_test.cpp burr_removal_test.cpp branch_pruning_test.cpp synthetic_twigs_test.cpp
          stage_chain_test.cpp
  LIBS pickline::skeleton pickline::morphology pickline_skeleton_test_support)

# Pixel-for-pixel comparison with OpenCV's contrib thinning: a host-only oracle (the contrib
# package exists for the host only; it is never a firmware dependency).
if(NOT CMAKE_CROSSCOMPILING)
  find_path(PICKLINE_XIMGPROC_INCLUDE_DIR opencv2/ximgproc.hpp PATH_SUFFIXES opencv4)
  find_library(PICKLINE_XIMGPROC_LIBRARY NAMES opencv_ximgproc)
  if(PICKLINE_XIMGPROC_INCLUDE_DIR AND PICKLINE_XIMGPROC_LIBRARY)
    pickline_test(pickline_skeleton_opencv_tests
      SOURCES zhang_suen_opencv_test.cpp
      LIBS pickline::skeleton pickline_skeleton_test_support pickline::opencv
           ${PICKLINE_XIMGPROC_LIBRARY})
  else()
    message(STATUS "skeleton: libopencv-contrib-dev not found, OpenCV thinning comparison skipped")
  endif()
endif()

# Google Benchmark of every stage; not run by ctest.
find_package(benchmark QUIET)
if(benchmark_FOUND AND NOT PICKLINE_SANITIZE)  # a benchmark means nothing under the sanitizers
  add_executable(pickline_skeleton_bench bench_stages.cpp)
  pickline_target_defaults(pickline_skeleton_bench)
  target_link_libraries(pickline_skeleton_bench PRIVATE pickline::skeleton pickline::morphology
                        pickline_skeleton_test_support benchmark::benchmark)
endif()
