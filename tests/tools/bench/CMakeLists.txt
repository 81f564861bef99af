# pickline-bench runs every suite once, on the bundled litchi scene and the workloads, and exits 0
# only when no benchmark failed (a stage refusing its input or erroring out); under qemu in the
# aarch64 build. The 50 000-point and 1920x1080 workloads are left to real benchmark runs.
if(TARGET pickline-bench)
  add_test(NAME pickline_bench.EverySuiteRunsOnce
           COMMAND pickline-bench --iterations 1 --replay ${PROJECT_SOURCE_DIR}/scenes/litchi-kinect-v2
                   "--benchmark_filter=-.*(50000|1920x1080).*")
  set_tests_properties(pickline_bench.EverySuiteRunsOnce PROPERTIES TIMEOUT 600)
  # The configuration's segmenter (GMM-Bayes with models/gmm/citrus.gmm); fails when the suite is
  # missing, as pickline-bench exits 1 when its filter matches nothing.
  add_test(NAME pickline_bench.ConfiguredSegmenterRunsOnce
           COMMAND pickline-bench --iterations 1 --config ${PROJECT_SOURCE_DIR}/board/host-replay/citrus.toml
                   --replay ${PROJECT_SOURCE_DIR}/scenes/citrus-d435i "--benchmark_filter=^segment/")
  set_tests_properties(pickline_bench.ConfiguredSegmenterRunsOnce PROPERTIES TIMEOUT 300)
endif()
