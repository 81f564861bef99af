find_package(GTest REQUIRED)
include(GoogleTest)

# Extra options for the test sources only, after the build type's (the last -O and -g win): the
# sanitize preset compiles the tests at -O1 (the code under test stays at its build type's -O2),
# since the gtest sources are most of that build's compile time and little of its run time.
set(PICKLINE_TEST_COMPILE_OPTIONS "" CACHE STRING "Compile options added for tests/ (a ;-list)")
add_compile_options(${PICKLINE_TEST_COMPILE_OPTIONS})

# One test executable per folder, discovered by ctest at test time (so the aarch64 build need not
# run qemu while building). Tests run from the source root, which PICKLINE_SOURCE_DIR also names.
function(pickline_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  pickline_target_defaults(${name})
  target_link_libraries(${name} PRIVATE ${T_LIBS} pickline_alloc_guard GTest::gtest GTest::gtest_main)
  if(CMAKE_CROSSCOMPILING_EMULATOR)
    # Built to run under qemu-user: a few tests that stall there know it.
    target_compile_definitions(${name} PRIVATE PICKLINE_UNDER_EMULATOR=1)
  endif()
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 120
                       WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                       PROPERTIES ENVIRONMENT "PICKLINE_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endfunction()

add_subdirectory(support)
set(PICKLINE_TEST_PARTS core drivers firmware tools algorithms integration board fuzz)
foreach(part IN LISTS PICKLINE_TEST_PARTS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
