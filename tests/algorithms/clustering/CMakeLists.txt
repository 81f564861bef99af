pickline_test(pickline_clustering_tests
  SOURCES grid_index_test.cpp dbscan_test.cpp adaptive_dbscan_test.cpp sklearn_oracle_test.cpp
          euclidean_clustering_test.cpp
          density_peaks_test.cpp
  LIBS pickline::clustering)
if(NOT CMAKE_CROSSCOMPILING)
  # The sklearn comparison runs the host's Python; it skips itself when sklearn is missing.
  target_compile_definitions(pickline_clustering_tests PRIVATE PICKLINE_HOST_ORACLE=1)
endif()

# Benchmarks: a separate executable, not run by ctest, built only when Google Benchmark is found.
find_package(benchmark QUIET)
if(benchmark_FOUND AND NOT PICKLINE_SANITIZE)  # a benchmark means nothing under the sanitizers
  add_executable(pickline_clustering_bench bench_geometry.cpp)
  pickline_target_defaults(pickline_clustering_bench)
  target_link_libraries(pickline_clustering_bench PRIVATE pickline::clustering pickline::registration
                        pickline::fitting benchmark::benchmark benchmark::benchmark_main)
endif()

# Euclidean clustering against PCL (libpcl-dev, a test oracle only): a separate executable, built
# on the host when PCL is installed.
if(NOT CMAKE_CROSSCOMPILING)
  find_package(PCL 1.10 QUIET COMPONENTS common search segmentation)
  if(PCL_FOUND)
    pickline_test(pickline_clustering_pcl_tests SOURCES pcl_oracle_test.cpp LIBS pickline::clustering)
    target_include_directories(pickline_clustering_pcl_tests SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
    target_link_libraries(pickline_clustering_pcl_tests PRIVATE ${PCL_LIBRARIES})
  else()
    message(STATUS "PCL not found: the Euclidean clustering PCL oracle test is not built")
  endif()
endif()
