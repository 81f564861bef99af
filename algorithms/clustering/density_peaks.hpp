// Density-peak clustering (Rodriguez & Laio 2014), as the citrus paper runs it (Sec. 2.2.3,
// Algorithm 1):
//   rho_i   = sum_{j != i} exp(-d_ij^2 / (2 d_c^2))                     (eq. 4)
//   delta_i = distance to the nearest point of higher density            (eq. 5)
//   centres: rho >= rhoMin and delta >= deltaMin                         (eq. 6, paper: 3 and 20)
//   every other point, in order of decreasing density, takes the cluster of its nearest denser point.
// d_c is the dcQuantile (paper: 2 %) quantile of the pairwise distances, and at most dcMax_mm when
// that is set (beyond the paper: the quantile of a frame with many fruits spread over the view is
// a large part of a fruit's radius, so the density of the points where two fruits touch, which
// counts both, outgrows each fruit's own peak and the two merge).
//
// Made fast and bounded, not an n x n matrix:
//  - d_c: the quantile of a histogram (4096 bins over the sample's extent, linear inside the bin)
//    of all pairwise distances among at most dcSamplePoints points taken at an even stride — all
//    pairs when the cloud is that small; no sort of the pairs.
//  - rho: the kernel is cut off at kernelCutoff * d_c (3 d_c: the dropped terms are each below
//    exp(-4.5) = 1.1 %), summed through the grid index (clustering/grid_index.hpp) with cells of
//    that radius; exp(-x) is read from a table of DensityKernel::kTableSize values over the
//    cut-off range, linear between entries (absolute error below 1e-6 at 3 d_c), built at
//    configure time from a fixed polynomial: the same bits on x86_64 and aarch64, and about 20
//    times cheaper than the polynomial per pair.
//  - density order: rho descending, ties by point index (a strict order, so "denser" is defined
//    for equal rho too).
//  - delta and the nearest denser point: the grid within the cut-off radius; a point with no
//    denser point there and rho >= rhoMin (it may be a centre) gets the exact delta by a scan of
//    all denser points. A point with rho < rhoMin and no denser point within the radius is an
//    isolated outlier: it cannot be a centre and gets no cluster (label -1, counted) instead of
//    being joined to a far cluster, which would bias the fruit's position. The densest point's
//    delta is its largest distance to any point (Rodriguez & Laio).
// Centres beyond maxClusters are not made centres (counted); their points join the nearest
// denser point's cluster. Clusters are numbered in density order of their centres.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "algorithms/clustering/grid_index.hpp"
#include "algorithms/core/arena.hpp"
#include "algorithms/core/error.hpp"
#include "algorithms/core/point_cloud.hpp"

namespace pickline::clustering {

struct DensityPeaksParams {
    double dcQuantile = 0.02;        // citrus paper Sec. 2.2.3 (Rodriguez & Laio: 1-2 %)
    double dcMax_mm = 0.0;           // d_c at most this; 0: the quantile alone (the paper)
    double rhoMin = 3.0;             // citrus paper Sec. 2.2.3: 3
    double deltaMin_mm = 20.0;       // citrus paper Sec. 2.2.3: 20
    double kernelCutoff = 3.0;       // kernel cut off at this many d_c
    std::size_t dcSamplePoints = 512;
    std::size_t maxPoints = 20000;
    std::size_t maxClusters = 64;
};

// The cut-off Gaussian kernel exp(-d^2 / (2 d_c^2)) for d <= cutoff * d_c, from a table.
class DensityKernel {
public:
    static constexpr std::size_t kTableSize = 2049;

    // Tabulates exp(-x) for x in [0, cutoff^2 / 2].
    void configure(double cutoff) noexcept;
    // For one frame's d_c.
    void setDc(float dc_mm) noexcept;
    // The kernel at squared distance d2 (mm^2), d2 <= (cutoff d_c)^2.
    double operator()(float d2) const noexcept {
        double t = static_cast<double>(d2) * scale_;
        if (t >= last_) t = last_;
        const auto i = static_cast<std::size_t>(t);
        const double f = t - static_cast<double>(i);
        return table_[i] + f * (table_[i + 1] - table_[i]);
    }

private:
    std::array<double, kTableSize + 1> table_{};
    double xMax_ = 4.5;
    double last_ = 0.0;    // kTableSize - 1
    double scale_ = 0.0;   // table index per mm^2
};

struct DensityPeaksResult {
    float dc_mm = 0.0f;
    std::uint32_t clusterCount = 0;
    std::uint32_t outliers = 0;          // label -1
    std::uint32_t centresDropped = 0;    // beyond maxClusters
    std::uint32_t exactDeltaScans = 0;   // points whose delta needed the scan of all denser points
};

class DensityPeaks {
public:
    static constexpr std::int32_t kNoCluster = -1;
    static constexpr std::uint32_t kNone = 0xFFFFFFFFu;

    Status configure(const DensityPeaksParams& params, Arena& arena) noexcept;

    // Clusters the cloud: labels[i] = cluster of point i, or kNoCluster. Fails on more points than
    // maxPoints or a non-finite coordinate. Never allocates.
    Expected<DensityPeaksResult> process(const PointCloud& cloud, std::span<std::int32_t> labels) noexcept;

    // Of the last process(), per point.
    std::span<const float> rho() const noexcept { return {rho_.data(), count_}; }
    std::span<const float> delta() const noexcept { return {delta_.data(), count_}; }
    std::span<const std::uint32_t> nearestDenser() const noexcept { return {denser_.data(), count_}; }
    const DensityKernel& kernel() const noexcept { return kernel_; }
    // Point indices by decreasing density.
    std::span<const std::uint32_t> order() const noexcept { return {order_.data(), count_}; }

private:
    float estimateDc(const PointCloud& cloud) noexcept;

    DensityPeaksParams params_{};
    GridIndex grid_;
    DensityKernel kernel_;
    std::size_t count_ = 0;
    std::span<float> rho_;
    std::span<float> delta_;
    std::span<std::uint32_t> denser_;
    std::span<std::uint32_t> order_;
    std::span<std::uint32_t> rank_;
    std::span<std::uint32_t> histogram_;
};

// exp(-x) for x >= 0 by range reduction and a fixed polynomial: the same bits on every platform
// (libm's exp may differ in the last bit between builds). Relative error below 1e-14.
double expNegative(double x) noexcept;

}  // namespace pickline::clustering
