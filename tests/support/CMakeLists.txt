# The allocation guard interposes malloc and operator new, so it must be linked into the test
# executable itself (an OBJECT library, not a static archive the linker may skip).
add_library(pickline_alloc_guard OBJECT alloc_guard.cpp)
pickline_target_defaults(pickline_alloc_guard)
# The interposed functions are named by the C library; these warnings do not apply to them.
target_compile_options(pickline_alloc_guard PRIVATE -Wno-missing-declarations)
