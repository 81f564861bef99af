// Least-squares sphere through 3D points, for the citrus fruit's centre and diameter: the
// algebraic fit (|p|^2 = 2 c.p + d, linear in c and d) as the start, then Gauss-Newton on the
// geometric residuals |p - c| - r; then up to `rounds` times the points farther than
// max(minTrim_mm, trimFactor * median absolute residual) from the sphere are dropped and the fit
// repeated from the algebraic start (flying pixels and leaf edges that took the fruit's label).
// Points more than maxBehind_mm behind the cluster's median depth are left out from the start. Double precision, fixed order: deterministic.
// (Kept in this pipeline's folder; a shared fitting/sphere_fit may replace it.)
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

namespace pickline::pipelines {

struct SphereFitParams {
    int iterations = 8;          // Gauss-Newton steps per fit
    int rounds = 3;              // trimming rounds
    double maxBehind_mm = 50.0;  // points this far behind the median depth are not the fruit's surface
    double trimFactor = 3.0;     // residual cut in median absolute residuals
    double minTrim_mm = 3.0;     // never cut closer than this (depth noise)
};

struct Sphere {
    double centre[3] = {0.0, 0.0, 0.0};
    double radius = 0.0;
    std::uint32_t inliers = 0;
    double rms_mm = 0.0;
};

// Fits the points idx[0..count) of x/y/z; `scratch` holds count doubles (residuals) and `keep`
// count bytes. False when fewer than 4 points or the system is degenerate.
bool fitSphere(const float* x, const float* y, const float* z, std::span<const std::uint32_t> idx,
               const SphereFitParams& params, std::span<double> scratch, std::span<std::uint8_t> keep,
               Sphere& out) noexcept;

}  // namespace pickline::pipelines
