# Compiler settings shared by every pickline target.

# Bit-for-bit identical results on x86_64 and aarch64 (DESIGN.md rule 4): no fused multiply-add
# contraction, no fast-math.
add_compile_options(-ffp-contract=off -fno-fast-math)

# The `fuzz` preset: every library instrumented for coverage-guided fuzzing with ASan + UBSan (and
# the libstdc++ bounds assertions, so that a span or vector indexed past its end stops the run);
# tests/fuzz links its targets with libFuzzer, the runtime of Debian's clang (libclang-rt-14-dev).
# The code itself is compiled by GCC: clang 14 cannot compile libstdc++ 12's <expected> (it lacks
# conditionally trivial special members, P0848), on which every pickline error path rests. GCC
# instruments with trace-pc (each basic block calls __sanitizer_cov_trace_pc, which
# tests/fuzz/gcc_coverage.cpp turns into libFuzzer's 8-bit edge counters) and trace-cmp (the
# comparison hooks libFuzzer defines itself).
option(PICKLINE_FUZZ "Build the libFuzzer targets of tests/fuzz" OFF)
if(PICKLINE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "GNU" OR NOT CMAKE_C_COMPILER_ID STREQUAL "GNU")
    message(FATAL_ERROR "PICKLINE_FUZZ instruments with GCC's -fsanitize-coverage=trace-pc (the `fuzz` preset)")
  endif()
  if(NOT PICKLINE_LIBFUZZER)
    file(GLOB found /usr/lib/llvm-*/lib/clang/*/lib/linux/libclang_rt.fuzzer-x86_64.a)
    list(SORT found)
    list(REVERSE found)
    if(found)
      list(GET found 0 first)
    endif()
  endif()
  set(PICKLINE_LIBFUZZER "${first}" CACHE FILEPATH "libFuzzer with its main (libclang_rt.fuzzer)")
  if(NOT EXISTS "${PICKLINE_LIBFUZZER}")
    message(FATAL_ERROR "PICKLINE_FUZZ: libFuzzer not found (install libclang-rt-14-dev, or set PICKLINE_LIBFUZZER)")
  endif()
  message(STATUS "libFuzzer: ${PICKLINE_LIBFUZZER}")
  add_compile_options(-fsanitize=address,undefined -fsanitize-coverage=trace-pc,trace-cmp
                      -fno-sanitize-recover=all -fno-omit-frame-pointer -D_GLIBCXX_ASSERTIONS)
  add_link_options(-fsanitize=address,undefined)
endif()

if(PICKLINE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# Strict warnings, as errors, for our own code only (third-party headers come in as SYSTEM).
function(pickline_target_defaults target)
  target_compile_options(${target} PRIVATE
    -Wall -Wextra -Wpedantic -Wconversion -Wsign-conversion -Wshadow -Wnon-virtual-dtor
    -Wold-style-cast -Wcast-align -Wdouble-promotion -Wformat=2
    -Wimplicit-fallthrough -Werror)
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
endfunction()

# C sources (the protocol header's consumers) get the same discipline.
function(pickline_c_target_defaults target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wconversion -Wshadow -Werror)
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
endfunction()
