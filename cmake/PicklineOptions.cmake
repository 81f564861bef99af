# Compiler settings shared by every pickline target.

# Bit-for-bit identical results on x86_64 and aarch64 (DESIGN.md rule 4): no fused multiply-add
# contraction, no fast-math.
add_compile_options(-ffp-contract=off -fno-fast-math)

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
