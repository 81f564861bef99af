# pickline-bench runs every suite once, on the bundled litchi scene and the workloads, and exits 0
# only when no benchmark failed (a stage refusing its input or erroring out); under qemu in the
# aarch64 build. The 50 000-point and 1920x1080 workloads are left to real benchmark runs.
if(TARGET pickline-bench)
  add_test(NAME pickline_bench.EverySuiteRunsOnce
           COMMAND pickline-bench --iterations 1 --replay ${PROJECT_SOURCE_DIR}/scenes/litchi-kinect-v2
                   "--benchmark_filter=-.*(50000|1920x1080).*")
  set_tests_properties(pickline_bench.EverySuiteRunsOnce PROPERTIES TIMEOUT 600)
endif()
