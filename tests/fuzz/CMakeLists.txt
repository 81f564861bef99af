# Fuzz targets for every input pickline takes from outside (issue 11), one LLVMFuzzerTestOneInput
# per file, each with its seed corpus in corpus/<name>/ (small; regression inputs of fixed
# findings go there too).
#  - PICKLINE_FUZZ (the `fuzz` preset: GCC coverage, libFuzzer, ASan + UBSan): each is a fuzzer,
#    pickline-fuzz-<name>, all built by the target `pickline-fuzzers`; tools/fuzz/run-fuzzers.sh
#    runs them. The names are written to ${CMAKE_BINARY_DIR}/fuzz-targets.txt for it.
#  - Other builds: each replays its committed corpus as the test Fuzz.<name>.Corpus, so that every
#    input ever found stays a regression test under GCC, the sanitizers and qemu.
add_library(pickline_fuzz_support STATIC fuzz_support.cpp)
pickline_target_defaults(pickline_fuzz_support)

set(PICKLINE_FUZZ_NAMES "")
if(PICKLINE_FUZZ)
  add_custom_target(pickline-fuzzers)
  # GCC's trace-pc hook as libFuzzer counters (gcc_coverage.cpp), linked into every fuzzer.
  add_library(pickline_fuzz_coverage OBJECT gcc_coverage.cpp)
  pickline_target_defaults(pickline_fuzz_coverage)
endif()

# pickline_fuzz_target(name SOURCES ... LIBS ...): skipped (with a note) when a library is absent.
function(pickline_fuzz_target name)
  cmake_parse_arguments(F "" "" "SOURCES;LIBS" ${ARGN})
  foreach(lib IN LISTS F_LIBS)
    if(NOT TARGET ${lib})
      message(STATUS "fuzz target ${name}: ${lib} is not built here, skipped")
      return()
    endif()
  endforeach()
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  # C sources (the controller side) compile as C99 with the C discipline, in their own object
  # library; the executable links as C++ (libFuzzer's runtime is C++).
  set(c_sources ${F_SOURCES})
  list(FILTER c_sources INCLUDE REGEX "\\.c$")
  list(FILTER F_SOURCES EXCLUDE REGEX "\\.c$")
  if(c_sources)
    add_library(pickline_fuzz_${name}_c OBJECT ${c_sources})
    set_target_properties(pickline_fuzz_${name}_c PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
                          C_EXTENSIONS OFF)
    pickline_c_target_defaults(pickline_fuzz_${name}_c)
    list(APPEND F_SOURCES $<TARGET_OBJECTS:pickline_fuzz_${name}_c>)
  endif()
  if(PICKLINE_FUZZ)
    set(exe pickline-fuzz-${name})
    add_executable(${exe} ${F_SOURCES} $<TARGET_OBJECTS:pickline_fuzz_coverage>)
    # Our __sanitizer_cov_trace_pc comes first and replaces libFuzzer's (see gcc_coverage.cpp).
    target_link_libraries(${exe} PRIVATE ${PICKLINE_LIBFUZZER})
    target_link_options(${exe} PRIVATE -Wl,--allow-multiple-definition)
    add_dependencies(pickline-fuzzers ${exe})
  else()
    set(exe pickline_fuzz_${name}_corpus)
    add_executable(${exe} ${F_SOURCES} corpus_replay_main.cpp)
    add_test(NAME Fuzz.${name}.Corpus COMMAND ${exe} ${corpus} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    pickline_test_compile(${exe})
  endif()
  pickline_target_defaults(${exe})
  set_target_properties(${exe} PROPERTIES LINKER_LANGUAGE CXX)
  target_link_libraries(${exe} PRIVATE ${F_LIBS} pickline_fuzz_support)
  set(PICKLINE_FUZZ_NAMES ${PICKLINE_FUZZ_NAMES} ${name} PARENT_SCOPE)
endfunction()

pickline_fuzz_target(protocol_decoder SOURCES protocol_decoder.c LIBS pickline::protocol)
pickline_fuzz_target(serial_link SOURCES serial_link.cpp LIBS pickline::controller_link)
pickline_fuzz_target(can_link SOURCES can_link.cpp LIBS pickline::controller_link)
pickline_fuzz_target(candump_line SOURCES candump_line.cpp LIBS pickline::link)
pickline_fuzz_target(config SOURCES config.cpp LIBS pickline::app)
pickline_fuzz_target(replay_manifest SOURCES replay_manifest.cpp LIBS pickline::replay)
pickline_fuzz_target(replay_calibration SOURCES replay_calibration.cpp LIBS pickline::replay)
pickline_fuzz_target(truth SOURCES truth.cpp LIBS pickline::evaluation)
pickline_fuzz_target(targets_file SOURCES targets_file.cpp LIBS pickline::evaluation)
pickline_fuzz_target(png SOURCES png.cpp LIBS pickline::image_io)
pickline_fuzz_target(pipeline SOURCES pipeline.cpp LIBS pickline::app)
pickline_fuzz_target(model_card SOURCES model_card.cpp LIBS pickline::segmentation_dnn)

if(PICKLINE_FUZZ)
  list(JOIN PICKLINE_FUZZ_NAMES "\n" names)
  file(WRITE ${CMAKE_BINARY_DIR}/fuzz-targets.txt "${names}\n")
endif()

# The seed writer (make_seeds.cpp), in builds without libFuzzer (built there so that it keeps compiling).
if(NOT PICKLINE_FUZZ)
  add_executable(pickline_fuzz_seeds make_seeds.cpp)
  pickline_target_defaults(pickline_fuzz_seeds)
  target_link_libraries(pickline_fuzz_seeds PRIVATE pickline::protocol pickline::link pickline::image_io
                        pickline::replay)
endif()
