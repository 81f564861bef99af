#include "tools/scenegen/background.hpp"

#include <cmath>
#include <cstdint>

namespace pickline::scenegen {

namespace {

double hashUnit(std::uint64_t seed, std::int64_t ix, std::int64_t iy) noexcept {
    std::uint64_t h = seed ^ (static_cast<std::uint64_t>(ix) * 0x9e3779b97f4a7c15ULL) ^
                      (static_cast<std::uint64_t>(iy) * 0xc2b2ae3d27d4eb4fULL);
    h = (h ^ (h >> 30)) * 0xbf58476d1ce4e5b9ULL;
    h = (h ^ (h >> 27)) * 0x94d049bb133111ebULL;
    h ^= h >> 31;
    return static_cast<double>(h >> 11) * 0x1.0p-53;
}

double smooth(double t) noexcept { return t * t * (3.0 - 2.0 * t); }

}  // namespace

double valueNoise(std::uint64_t seed, double x_mm, double y_mm, double cell_mm) noexcept {
    const double gx = x_mm / cell_mm;
    const double gy = y_mm / cell_mm;
    const double fx = std::floor(gx);
    const double fy = std::floor(gy);
    const auto ix = static_cast<std::int64_t>(fx);
    const auto iy = static_cast<std::int64_t>(fy);
    const double tx = smooth(gx - fx);
    const double ty = smooth(gy - fy);
    const double a = hashUnit(seed, ix, iy);
    const double b = hashUnit(seed, ix + 1, iy);
    const double c = hashUnit(seed, ix, iy + 1);
    const double d = hashUnit(seed, ix + 1, iy + 1);
    const double top = a + (b - a) * tx;
    const double bottom = c + (d - c) * tx;
    return top + (bottom - top) * ty;
}

BackgroundSample sampleBackground(const Scene& scene, Vec3 origin_mm, Vec3 direction, double skyShare) {
    BackgroundSample s;
    const double t = direction.z > 1e-6 ? (scene.backgroundDepth_mm - origin_mm.z) / direction.z : 1e9;
    const Vec3 p = origin_mm + direction * t;
    // Two octaves: large clumps of foliage and smaller gaps in them.
    const double coarse = valueNoise(scene.backgroundSeed, p.x, p.y, 700.0);
    const double fine = valueNoise(scene.backgroundSeed ^ 0x5555ULL, p.x, p.y, 180.0);
    const double n = 0.7 * coarse + 0.3 * fine;
    // More sky towards the top of the view (-y).
    const double height = -p.y / scene.backgroundDepth_mm;
    s.sky = n + 0.35 * height > 1.0 - skyShare;
    s.z_mm = p.z;
    s.shade = fine;
    return s;
}

}  // namespace pickline::scenegen
