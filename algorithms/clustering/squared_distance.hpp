// The one definition of the distance between two points, used by every neighbour query and by
// the brute-force references in the tests, so that "exact" means bit-identical: float32,
// (dx*dx + dy*dy) + dz*dz in that order, no fused multiply-add (-ffp-contract=off).
// Symmetric bit for bit, since negating a difference is exact.
#pragma once

namespace pickline::clustering {

inline float squaredDistance(float ax, float ay, float az, float bx, float by, float bz) noexcept {
    const float dx = ax - bx;
    const float dy = ay - by;
    const float dz = az - bz;
    return dx * dx + dy * dy + dz * dz;
}

}  // namespace pickline::clustering
