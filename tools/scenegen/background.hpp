// What lies behind the tree: a far canopy wall at the scene's background depth with holes of open
// sky, as a smooth value-noise pattern fixed in the depth camera frame, so both cameras see the
// same background.
#pragma once

#include "tools/scenegen/scene.hpp"
#include "tools/scenegen/vec3.hpp"

namespace pickline::scenegen {

struct BackgroundSample {
    bool sky = false;       // open sky: no depth return
    double z_mm = 0.0;      // depth-frame z of the canopy wall point (when not sky)
    double shade = 0.0;     // 0..1 texture value for the colour
};

// The background along the ray from `origin_mm` in unit direction `direction` (depth frame).
// `skyShare` is the fraction of the wall that is sky.
BackgroundSample sampleBackground(const Scene& scene, Vec3 origin_mm, Vec3 direction, double skyShare);

// Smooth value noise in [0, 1) on a grid of `cell_mm`, from integer hashing and bilinear
// interpolation with a smoothstep weight: the same on every machine.
double valueNoise(std::uint64_t seed, double x_mm, double y_mm, double cell_mm) noexcept;

}  // namespace pickline::scenegen
