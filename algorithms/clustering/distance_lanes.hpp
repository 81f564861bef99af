// The neighbour test of squared_distance.hpp on four points at once: GCC/Clang vector types of
// four float32 lanes, which the compiler maps to one Advanced SIMD register on aarch64 and one
// SSE register on x86_64. Every lane computes exactly squaredDistance's expression
// ((dx*dx + dy*dy) + dz*dz, float32, no fused multiply-add under -ffp-contract=off), so a lane's
// verdict equals the scalar one bit for bit.
//
// Runs of a grid's sorted SoA arrays are read four points at a time from their first point; the
// lanes past the run's end are masked off, so the arrays must be readable kLanes - 1 entries past
// their last point (GridIndex pads its sorted arrays so).
#pragma once

#include <bit>
#include <cstdint>
#include <cstring>

#if defined(__ARM_NEON)
#include <arm_neon.h>
#elif defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace pickline::clustering::lanes {

inline constexpr std::uint32_t kLanes = 4;

using Float4 = float __attribute__((vector_size(16)));
using Int4 = std::int32_t __attribute__((vector_size(16)));

inline Float4 load(const float* p) noexcept {
    Float4 v;
    std::memcpy(&v, p, sizeof v);
    return v;
}
inline Int4 load(const std::int32_t* p) noexcept {
    Int4 v;
    std::memcpy(&v, p, sizeof v);
    return v;
}
inline void store(std::int32_t* p, Int4 v) noexcept { std::memcpy(p, &v, sizeof v); }
inline Float4 broadcast(float v) noexcept { return Float4{v, v, v, v}; }
inline Int4 broadcast(std::int32_t v) noexcept { return Int4{v, v, v, v}; }

// A query point and radius in every lane.
struct Query {
    Float4 x, y, z, radius2;
    Query(float qx, float qy, float qz, float r2) noexcept
        : x(broadcast(qx)), y(broadcast(qy)), z(broadcast(qz)), radius2(broadcast(r2)) {}
};

// Lane l all ones when squaredDistance(q, point t + l) <= radius2, else zero.
inline Int4 within(const Query& q, const float* x, const float* y, const float* z,
                   std::uint32_t t) noexcept {
    const Float4 dx = q.x - load(x + t);
    const Float4 dy = q.y - load(y + t);
    const Float4 dz = q.z - load(z + t);
    return dx * dx + dy * dy + dz * dz <= q.radius2;
}

// Lane l all ones when t + l < end.
inline Int4 before(std::uint32_t t, std::uint32_t end) noexcept {
    const Int4 index = broadcast(static_cast<std::int32_t>(t)) + Int4{0, 1, 2, 3};
    return index < broadcast(static_cast<std::int32_t>(end));
}

// Bit l set when lane l is all ones (lanes are all ones or zero).
inline unsigned bits(Int4 m) noexcept {
#if defined(__ARM_NEON)
    return static_cast<unsigned>(vaddvq_s32(std::bit_cast<int32x4_t>(m & Int4{1, 2, 4, 8})));
#elif defined(__SSE2__)
    return static_cast<unsigned>(_mm_movemask_ps(std::bit_cast<__m128>(m)));
#else
    const Int4 b = m & Int4{1, 2, 4, 8};
    return static_cast<unsigned>(b[0] | b[1] | b[2] | b[3]);
#endif
}

// The sum of the four lanes.
inline std::int32_t sum(Int4 v) noexcept {
#if defined(__ARM_NEON)
    return vaddvq_s32(std::bit_cast<int32x4_t>(v));
#else
    return v[0] + v[1] + v[2] + v[3];
#endif
}

// How many points of the run [begin, end) are within the radius of q.
inline std::uint32_t countWithin(const Query& q, const float* x, const float* y, const float* z,
                                 std::uint32_t begin, std::uint32_t end) noexcept {
    Int4 count = broadcast(0);
    for (std::uint32_t t = begin; t < end; t += kLanes) {
        count -= within(q, x, y, z, t) & before(t, end);  // all ones is -1
    }
    return static_cast<std::uint32_t>(sum(count));
}

}  // namespace pickline::clustering::lanes
