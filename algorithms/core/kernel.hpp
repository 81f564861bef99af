// Which implementation of a stage that has a vector kernel runs.
//
//  - kVector: the kernel written for SIMD — bit-parallel 64-pixel words, or fixed-width lane
//    loops over structure-of-arrays data that GCC maps to Advanced SIMD on aarch64 (and to SSE on
//    x86_64) — the default.
//  - kScalar: the plain scalar form it replaced, kept as the reference: the stage's tests check
//    that both give identical output, and the benchmarks measure what the vector one gains.
#pragma once

#include <cstdint>

namespace pickline {

enum class Kernel : std::uint8_t { kVector, kScalar };

inline constexpr const char* kernelName(Kernel k) noexcept {
    return k == Kernel::kVector ? "vector" : "scalar";
}

}  // namespace pickline
