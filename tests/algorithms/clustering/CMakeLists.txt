pickline_test(pickline_clustering_tests
  SOURCES grid_index_test.cpp dbscan_test.cpp adaptive_dbscan_test.cpp sklearn_oracle_test.cpp
          density_peaks_test.cpp
  LIBS pickline::clustering)
if(NOT CMAKE_CROSSCOMPILING)
  # The sklearn comparison runs the host's Python; it skips itself when sklearn is missing.
  target_compile_definitions(pickline_clustering_tests PRIVATE PICKLINE_HOST_ORACLE=1)
endif()

# Benchmarks: a separate executable, not run by ctest, built only when Google Benchmark is found.
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(pickline_clustering_bench bench_geometry.cpp)
  pickline_target_defaults(pickline_clustering_bench)
  target_link_libraries(pickline_clustering_bench PRIVATE pickline::clustering pickline::registration
                        pickline::fitting benchmark::benchmark benchmark::benchmark_main)
endif()
