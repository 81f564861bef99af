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
                      pickline::registration benchmark::benchmark)
