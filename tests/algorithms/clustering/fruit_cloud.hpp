// Fruit-like test clouds for Euclidean clustering: visible caps of spheres (the camera-facing
// half, sampled on a jittered angular grid about 2 mm apart), some touching or nearly touching,
// plus scattered stray points. Deterministic through pickline::Random.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "algorithms/core/point_cloud.hpp"
#include "algorithms/core/random.hpp"

namespace pickline::test {

struct FruitCloudSpec {
    int fruits = 8;
    double minRadius_mm = 25.0;
    double maxRadius_mm = 45.0;
    double step_mm = 2.0;
    double noise_mm = 0.8;
    std::size_t strays = 60;
    std::uint64_t seed = 1;
};

inline void makeFruitCloud(const FruitCloudSpec& spec, PointCloud& cloud) {
    Random rng(spec.seed);
    cloud.clear();
    double cx = -300.0;
    for (int f = 0; f < spec.fruits; ++f) {
        const double r = rng.uniform(spec.minRadius_mm, spec.maxRadius_mm);
        // Neighbours 0-10 mm apart between surfaces, so some pairs nearly touch.
        cx += r + rng.uniform(0.0, 10.0);
        const double cy = rng.uniform(-60.0, 60.0);
        const double cz = rng.uniform(700.0, 900.0);
        const int rings = static_cast<int>(r * 1.5707963 / spec.step_mm) + 1;
        for (int i = 0; i <= rings; ++i) {
            const double polar = 1.5707963 * i / rings;  // 0: facing the camera
            const int around = static_cast<int>(2.0 * 3.14159265 * r * std::sin(polar) / spec.step_mm) + 1;
            for (int j = 0; j < around; ++j) {
                const double azimuth = 2.0 * 3.14159265 * (j + rng.uniform(0.0, 0.3)) / around;
                const double rr = r + spec.noise_mm * rng.normalish();
                cloud.push(static_cast<float>(cx + rr * std::sin(polar) * std::cos(azimuth)),
                           static_cast<float>(cy + rr * std::sin(polar) * std::sin(azimuth)),
                           static_cast<float>(cz - rr * std::cos(polar)), 0);
            }
        }
        cx += r;
    }
    for (std::size_t s = 0; s < spec.strays; ++s) {
        cloud.push(static_cast<float>(rng.uniform(-350.0, cx + 50.0)),
                   static_cast<float>(rng.uniform(-120.0, 120.0)),
                   static_cast<float>(rng.uniform(650.0, 950.0)), 0);
    }
}

}  // namespace pickline::test
