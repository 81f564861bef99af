# The soak script: its RSS check on recorded samples (a leak must fail it, a flat run pass), a
# short soak of the built pickline on a bundled scene that fails when RSS grows, and a short faulted
# soak of every profile whose counters must add up.
if(NOT CMAKE_CROSSCOMPILING)
  add_test(NAME Soak.FlatSamplesPass
           COMMAND /usr/bin/python3 tools/soak/pickline-soak --analyse tests/tools/soak/flat_rss.csv
                   --max-growth-kib 256
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  add_test(NAME Soak.GrowingSamplesFail
           COMMAND /usr/bin/python3 tools/soak/pickline-soak --analyse tests/tools/soak/growing_rss.csv
                   --max-growth-kib 256
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(Soak.GrowingSamplesFail PROPERTIES WILL_FAIL TRUE)
  add_test(NAME Soak.ShortRunKeepsRssFlat
           COMMAND /usr/bin/python3 tools/soak/pickline-soak --pickline $<TARGET_FILE:pickline>
                   --replay scenes/citrus-d435i --profile inspect --frames 1500 --interval-s 0.2
                   --max-growth-kib 512 --out ${CMAKE_CURRENT_BINARY_DIR}/short
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  # Under ASan freed blocks wait in a quarantine, so RSS grows with any allocate/free churn even
  # where the plain build's stays flat: the check runs with the quarantine off there (the other
  # options as the sanitize preset sets them; a plain build ignores the variable).
  set_tests_properties(Soak.ShortRunKeepsRssFlat PROPERTIES TIMEOUT 300
                       ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:quarantine_size_mb=0")
  # Every profile on its bundled scene with faults injected at 5 % of the grabs: no crash, and every
  # injected fault reported (the counters add up). Too short for the RSS check.
  add_test(NAME Soak.ShortFaultedRunAddsUp
           COMMAND /usr/bin/python3 tools/soak/pickline-soak --pickline $<TARGET_FILE:pickline>
                   --frames 300 --inject-faults 11 --fault-rate 0.05 --jobs 3 --interval-s 0.2 --no-rss-check
                   --out ${CMAKE_CURRENT_BINARY_DIR}/faulted
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(Soak.ShortFaultedRunAddsUp PROPERTIES TIMEOUT 300)
endif()
