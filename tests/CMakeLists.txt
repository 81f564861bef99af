find_package(GTest REQUIRED)
include(GoogleTest)

# How the test executables are compiled (not the code under test, and not the benchmark and timing
# programs that live under tests/, which keep their build type's flags):
# - PICKLINE_TEST_COMPILE_OPTIONS come after the build type's options (the last -O and -g win):
#   the presets compile the gtest sources at -O1 — they are most of each build's compile time and
#   little of its run time, while the code under test keeps -O2/-O3.
# - PICKLINE_TEST_UNITY compiles each test executable's sources in batches of up to 16 as one
#   translation unit, so gtest's and Eigen's headers are read and their inline code compiled once
#   a batch instead of once a file. Names at file scope in a test source must therefore be unique
#   within its executable (shared helpers live in tests/support or a folder's support library).
set(PICKLINE_TEST_COMPILE_OPTIONS "" CACHE STRING "Compile options added for the test executables (a ;-list)")
option(PICKLINE_TEST_UNITY "Compile each test executable's sources in unity batches" ON)

function(pickline_test_compile target)
  target_compile_options(${target} PRIVATE ${PICKLINE_TEST_COMPILE_OPTIONS})
  set_target_properties(${target} PROPERTIES UNITY_BUILD ${PICKLINE_TEST_UNITY} UNITY_BUILD_BATCH_SIZE 16)
endfunction()

# One test executable per folder, discovered by ctest at test time (so the aarch64 build need not
# run qemu while building). Tests run from the source root, which PICKLINE_SOURCE_DIR also names.
function(pickline_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  pickline_target_defaults(${name})
  pickline_test_compile(${name})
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
