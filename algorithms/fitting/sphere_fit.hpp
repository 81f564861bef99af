// Fruit centres from a cluster of surface points (guava paper Sec. 2.2.2 and Sec. 3.2):
//
//   meanCentre            the "bounding box" method: the mean of the cluster's points (the paper,
//                         after its ref. [4], uses the mean of the cluster as the centre); it lies
//                         on the visible side of the fruit, about r/2 short of the true centre.
//   fitSphereLeastSquares linear least squares on the algebraic sphere |p|^2 = 2 c.p + d, in
//                         coordinates centred on the mean (conditioning), from 4x4 normal equations
//                         solved by Gaussian elimination with partial pivoting; r^2 = d + |c|^2.
//   RansacSphere          the robust variant the paper uses for its ground truth (its ref. [37]):
//                         4-point candidate spheres, inliers within a distance of the surface,
//                         radius limits, the best candidate refitted by least squares on its
//                         inliers.
//
// Arithmetic in double with sums in index order; random draws from the caller's seeded generator,
// so results are the same on every machine. Nothing here allocates after configure().
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include <Eigen/Core>

#include "algorithms/core/arena.hpp"
#include "algorithms/core/error.hpp"
#include "algorithms/core/random.hpp"

namespace pickline::fitting {

// Points x/y/z (mm, SoA) selected by `index`.
struct PointSubset {
    const float* x = nullptr;
    const float* y = nullptr;
    const float* z = nullptr;
    std::span<const std::uint32_t> index;

    Eigen::Vector3d at(std::size_t k) const noexcept {
        const std::uint32_t i = index[k];
        return {static_cast<double>(x[i]), static_cast<double>(y[i]), static_cast<double>(z[i])};
    }
};

struct Sphere {
    Eigen::Vector3d centre_mm = Eigen::Vector3d::Zero();
    double radius_mm = 0.0;
};

// Mean of the points; zero for an empty subset.
Eigen::Vector3d meanCentre(const PointSubset& points) noexcept;

// Least-squares sphere. Fails (kInvalidArgument) on fewer than 4 points or points that fix no
// sphere (coplanar or collinear within rounding).
Expected<Sphere> fitSphereLeastSquares(const PointSubset& points) noexcept;

// Share of points within `threshold_mm` of the sphere's surface (0 for an empty subset).
double sphereInlierShare(const PointSubset& points, const Sphere& sphere, double threshold_mm) noexcept;

struct RansacSphereParams {
    std::uint32_t iterations = 200;   // 4-point candidates; pipeline choice
    double inlierThreshold_mm = 5.0;  // | |p - c| - r | within this; about the depth noise at 1 m
    double minRadius_mm = 10.0;       // candidates outside the radius limits are refused
    double maxRadius_mm = 120.0;
    std::size_t maxPoints = 8192;     // capacity: largest subset
};

struct RansacSphereResult {
    Sphere sphere;
    std::uint32_t inliers = 0;     // of the refitted sphere
    std::uint32_t candidates = 0;  // candidates that gave a sphere within the radius limits
};

class RansacSphere {
public:
    Status configure(const RansacSphereParams& params, Arena& arena) noexcept;

    // Fails on more points than configured, fewer than 4, or no candidate within the limits.
    Expected<RansacSphereResult> fit(const PointSubset& points, Random& random) noexcept;

private:
    std::uint32_t countInliers(const PointSubset& points, const Sphere& s) const noexcept;

    RansacSphereParams params_{};
    std::span<std::uint32_t> inliers_;
};

}  // namespace pickline::fitting
