# pickline-bench: per-stage and per-profile suites (Google Benchmark). Built when Google Benchmark
# is found; installed by the package so that a crew runs the same suites on the board.
find_package(benchmark QUIET)
if(NOT benchmark_FOUND)
  message(STATUS "pickline-bench: Google Benchmark not found, not built")
  return()
endif()

add_library(pickline_bench_support STATIC workloads.cpp npy_file.cpp)
pickline_target_defaults(pickline_bench_support)
target_link_libraries(pickline_bench_support PUBLIC pickline::core PRIVATE pickline::opencv)

add_executable(pickline-bench bench_main.cpp stage_benchmarks.cpp)
pickline_target_defaults(pickline-bench)
target_link_libraries(pickline-bench PRIVATE pickline_bench_support pickline::app pickline::scenegen
                      pickline::clustering pickline::fitting pickline::morphology pickline::skeleton
                      pickline::registration pickline::segmentation_dnn pickline::detection pickline::bunch_survey
                      benchmark::benchmark)

# PCL's Euclidean clustering as a peer (host only, when libpcl-dev is found).
if(NOT CMAKE_CROSSCOMPILING)
  find_package(PCL 1.10 QUIET COMPONENTS common search segmentation)
  if(PCL_FOUND)
    add_executable(pickline-pcl-peer pcl_peer.cpp)
    pickline_target_defaults(pickline-pcl-peer)
    target_include_directories(pickline-pcl-peer SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
    target_link_libraries(pickline-pcl-peer PRIVATE pickline_bench_support ${PCL_LIBRARIES})
  endif()
endif()
