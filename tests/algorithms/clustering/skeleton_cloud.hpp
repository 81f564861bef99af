// Skeleton-like test clouds: a few branches, each a wandering polyline sampled every ~2.7 mm (one
// Kinect v2 depth pixel at about 1 m), with a little depth noise, plus scattered outliers. Shared by
// the clustering tests and benchmarks; deterministic through pickline::Random.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

#include <Eigen/Core>

#include "algorithms/core/point_cloud.hpp"
#include "algorithms/core/random.hpp"

namespace pickline::test {

struct SkeletonCloudSpec {
    std::size_t points = 800;
    int branches = 8;
    double step_mm = 2.7;
    double noise_mm = 0.5;
    double outlierFraction = 0.02;
    std::uint64_t seed = 1;
};

inline void makeSkeletonCloud(const SkeletonCloudSpec& spec, PointCloud& cloud) {
    Random rng(spec.seed);
    cloud.clear();
    const auto outliers = static_cast<std::size_t>(static_cast<double>(spec.points) * spec.outlierFraction);
    const std::size_t onBranches = spec.points - outliers;
    const std::size_t perBranch = onBranches / static_cast<std::size_t>(spec.branches);
    for (int b = 0; b < spec.branches; ++b) {
        double x = rng.uniform(-400.0, 400.0);
        double y = rng.uniform(-300.0, 300.0);
        double z = rng.uniform(650.0, 1100.0);
        double dx = rng.uniform(-0.3, 0.3);
        double dy = -1.0;
        double dz = rng.uniform(-0.2, 0.2);
        const std::size_t count = b + 1 == spec.branches ? onBranches - perBranch * static_cast<std::size_t>(b) : perBranch;
        for (std::size_t i = 0; i < count; ++i) {
            dx += 0.05 * rng.normalish();
            dz += 0.02 * rng.normalish();
            const double norm = std::sqrt(dx * dx + dy * dy + dz * dz);
            x += spec.step_mm * dx / norm;
            y += spec.step_mm * dy / norm;
            z += spec.step_mm * dz / norm;
            // One draw per statement: argument evaluation order differs between compilers/targets.
            const double nx = rng.normalish();
            const double ny = rng.normalish();
            const double nz = rng.normalish();
            cloud.push(static_cast<float>(x + spec.noise_mm * nx), static_cast<float>(y + spec.noise_mm * ny),
                       static_cast<float>(z + spec.noise_mm * nz), static_cast<std::uint32_t>(cloud.size()));
        }
    }
    for (std::size_t i = 0; i < outliers; ++i) {
        const double ox = rng.uniform(-450.0, 450.0);
        const double oy = rng.uniform(-350.0, 350.0);
        const double oz = rng.uniform(600.0, 1150.0);
        cloud.push(static_cast<float>(ox), static_cast<float>(oy), static_cast<float>(oz),
                   static_cast<std::uint32_t>(cloud.size()));
    }
}

// Three draws in a fixed order (never as arguments of one call, whose evaluation order is
// unspecified and differs between x86_64 and aarch64 builds).
template <typename Draw>
inline Eigen::Vector3d draw3(Draw&& draw) {
    const double a = draw();
    const double b = draw();
    const double c = draw();
    return {a, b, c};
}

// Uniform random points in a box (mm); `grid_mm` > 0 snaps them to a lattice, so that many lie
// exactly on cell boundaries and many distances tie.
inline void makeBoxCloud(std::size_t n, double side_mm, double grid_mm, std::uint64_t seed,
                         PointCloud& cloud) {
    Random rng(seed);
    cloud.clear();
    for (std::size_t i = 0; i < n; ++i) {
        double p[3];
        for (double& v : p) {
            v = rng.uniform(-side_mm / 2, side_mm / 2);
            if (grid_mm > 0) v = std::floor(v / grid_mm) * grid_mm;
        }
        cloud.push(static_cast<float>(p[0]), static_cast<float>(p[1]),
                   static_cast<float>(p[2] + 900.0), static_cast<std::uint32_t>(i));
    }
}

}  // namespace pickline::test
