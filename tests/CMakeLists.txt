find_package(GTest REQUIRED)
include(GoogleTest)

# Every suite: one executable per folder, discovered by ctest (at test time, so that the
# aarch64 build need not run qemu while building).
function(pickline_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  pickline_target_defaults(${name})
  target_link_libraries(${name} PRIVATE ${T_LIBS} pickline_alloc_guard GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                       WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                       PROPERTIES ENVIRONMENT "PICKLINE_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endfunction()

add_subdirectory(support)
add_subdirectory(core)
add_subdirectory(drivers)
