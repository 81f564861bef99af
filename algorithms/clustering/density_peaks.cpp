#include "algorithms/clustering/density_peaks.hpp"

#include <algorithm>
#include <cmath>

namespace pickline::clustering {

namespace {

constexpr std::size_t kHistogramBins = 4096;

}  // namespace

double expNegative(double x) noexcept {
    if (!(x >= 0.0)) return 1.0;
    if (x > 700.0) return 0.0;
    constexpr double kLn2 = 0.69314718055994530942;
    const double k = std::floor(x / kLn2);
    const double r = x - k * kLn2;  // [0, ln 2)
    // exp(-r) by its Taylor series to r^17 / 17! (remainder below 1e-17 on [0, ln 2)).
    double term = 1.0;
    double sum = 1.0;
    for (int n = 1; n <= 17; ++n) {
        term = term * (-r) / static_cast<double>(n);
        sum += term;
    }
    return std::ldexp(sum, -static_cast<int>(k));
}

void DensityKernel::configure(double cutoff) noexcept {
    xMax_ = cutoff * cutoff / 2.0;
    last_ = static_cast<double>(kTableSize - 1);
    for (std::size_t i = 0; i < kTableSize; ++i) {
        table_[i] = expNegative(xMax_ * static_cast<double>(i) / last_);
    }
    table_[kTableSize] = table_[kTableSize - 1];  // read by the interpolation at the last entry
}

void DensityKernel::setDc(float dc_mm) noexcept {
    const double dc = static_cast<double>(dc_mm);
    scale_ = last_ / (xMax_ * 2.0 * dc * dc);
}

Status DensityPeaks::configure(const DensityPeaksParams& params, Arena& arena) noexcept {
    if (!(params.dcQuantile > 0.0 && params.dcQuantile < 1.0)) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange, "density peaks: d_c quantile %g must be in (0, 1)",
                             params.dcQuantile);
    }
    if (!(params.kernelCutoff >= 1.0 && params.kernelCutoff <= 10.0)) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange, "density peaks: kernel cut-off %g must be 1..10 d_c",
                             params.kernelCutoff);
    }
    if (params.maxPoints == 0 || params.dcSamplePoints < 2 || params.maxClusters == 0 ||
        !(params.rhoMin >= 0.0) || !(params.deltaMin_mm >= 0.0) || !(params.dcMax_mm >= 0.0)) {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument,
                             "density peaks: maxPoints, maxClusters must be positive, dcSamplePoints >= 2, "
                             "rhoMin, deltaMin and dcMax >= 0");
    }
    params_ = params;
    kernel_.configure(params.kernelCutoff);
    PICKLINE_TRY(grid_.configure(params.maxPoints, arena));
    const std::size_t n = params.maxPoints;
    auto rho = arena.allocate<float>(n, "density_peaks.rho");
    if (!rho) return std::unexpected(rho.error());
    rho_ = *rho;
    auto delta = arena.allocate<float>(n, "density_peaks.delta");
    if (!delta) return std::unexpected(delta.error());
    delta_ = *delta;
    auto denser = arena.allocate<std::uint32_t>(n, "density_peaks.nearest_denser");
    if (!denser) return std::unexpected(denser.error());
    denser_ = *denser;
    auto order = arena.allocate<std::uint32_t>(n, "density_peaks.order");
    if (!order) return std::unexpected(order.error());
    order_ = *order;
    auto rank = arena.allocate<std::uint32_t>(n, "density_peaks.rank");
    if (!rank) return std::unexpected(rank.error());
    rank_ = *rank;
    auto hist = arena.allocate<std::uint32_t>(kHistogramBins, "density_peaks.dc_histogram");
    if (!hist) return std::unexpected(hist.error());
    histogram_ = *hist;
    count_ = 0;
    return {};
}

float DensityPeaks::estimateDc(const PointCloud& cloud) noexcept {
    const std::size_t n = cloud.size();
    const std::size_t m = std::min(n, params_.dcSamplePoints);
    const float* x = cloud.x();
    const float* y = cloud.y();
    const float* z = cloud.z();
    // Sample i is point floor(i * n / m): all points when m == n.
    auto at = [n, m](std::size_t i) { return static_cast<std::size_t>((static_cast<std::uint64_t>(i) * n) / m); };
    float lo[3] = {x[0], y[0], z[0]};
    float hi[3] = {x[0], y[0], z[0]};
    for (std::size_t i = 0; i < m; ++i) {
        const std::size_t p = at(i);
        lo[0] = std::min(lo[0], x[p]);
        hi[0] = std::max(hi[0], x[p]);
        lo[1] = std::min(lo[1], y[p]);
        hi[1] = std::max(hi[1], y[p]);
        lo[2] = std::min(lo[2], z[p]);
        hi[2] = std::max(hi[2], z[p]);
    }
    const float extent = std::sqrt(squaredDistance(lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]));
    if (!(extent > 0.0f)) return GridIndex::kMinCellSize_mm;
    const float binWidth = extent / static_cast<float>(kHistogramBins);
    std::fill(histogram_.begin(), histogram_.end(), 0u);
    for (std::size_t i = 0; i < m; ++i) {
        const std::size_t p = at(i);
        for (std::size_t j = i + 1; j < m; ++j) {
            const std::size_t q = at(j);
            const float d = std::sqrt(squaredDistance(x[p], y[p], z[p], x[q], y[q], z[q]));
            auto bin = static_cast<std::size_t>(d / binWidth);
            if (bin >= kHistogramBins) bin = kHistogramBins - 1;
            ++histogram_[bin];
        }
    }
    const double pairs = static_cast<double>(m) * static_cast<double>(m - 1) / 2.0;
    const double target = params_.dcQuantile * pairs;
    double below = 0.0;
    for (std::size_t b = 0; b < kHistogramBins; ++b) {
        const double inBin = histogram_[b];
        if (below + inBin >= target && inBin > 0.0) {
            const double frac = (target - below) / inBin;
            const double dc = (static_cast<double>(b) + frac) * static_cast<double>(binWidth);
            return std::max(static_cast<float>(dc), GridIndex::kMinCellSize_mm);
        }
        below += inBin;
    }
    return extent;
}

Expected<DensityPeaksResult> DensityPeaks::process(const PointCloud& cloud,
                                                   std::span<std::int32_t> labels) noexcept {
    const std::size_t n = cloud.size();
    if (n > params_.maxPoints || labels.size() < n) {
        return PICKLINE_FAIL(ErrorCode::kCapacity,
                             "density peaks: %zu points for %zu configured and %zu labels", n,
                             params_.maxPoints, labels.size());
    }
    count_ = n;
    DensityPeaksResult result;
    if (n == 0) return result;
    const float* x = cloud.x();
    const float* y = cloud.y();
    const float* z = cloud.z();
    if (n == 1) {
        rho_[0] = 0.0f;
        delta_[0] = 0.0f;
        denser_[0] = kNone;
        order_[0] = 0;
        labels[0] = params_.rhoMin <= 0.0 ? 0 : kNoCluster;
        result.clusterCount = labels[0] == 0 ? 1 : 0;
        result.outliers = labels[0] == 0 ? 0 : 1;
        return result;
    }
    float dc = estimateDc(cloud);
    if (params_.dcMax_mm > 0.0) dc = std::min(dc, std::max(static_cast<float>(params_.dcMax_mm), GridIndex::kMinCellSize_mm));
    result.dc_mm = dc;
    const float radius = static_cast<float>(params_.kernelCutoff) * dc;
    const float radius2 = radius * radius;
    PICKLINE_TRY(grid_.build(cloud, radius));
    kernel_.setDc(dc);
    const DensityKernel& kernel = kernel_;
    // eq. 4 with the cut-off kernel.
    for (std::size_t i = 0; i < n; ++i) {
        double sum = 0.0;
        const auto self = static_cast<std::uint32_t>(i);
        grid_.forEachWithin(x[i], y[i], z[i], radius2, [&](std::uint32_t j, float d2) noexcept {
            if (j != self) sum += kernel(d2);
        });
        rho_[i] = static_cast<float>(sum);
    }
    for (std::size_t i = 0; i < n; ++i) order_[i] = static_cast<std::uint32_t>(i);
    const float* rho = rho_.data();
    std::sort(order_.begin(), order_.begin() + static_cast<std::ptrdiff_t>(n),
              [rho](std::uint32_t a, std::uint32_t b) { return rho[a] > rho[b] || (rho[a] == rho[b] && a < b); });
    for (std::size_t r = 0; r < n; ++r) rank_[order_[r]] = static_cast<std::uint32_t>(r);
    // eq. 5: nearest denser point (lower rank), ties by the lower rank.
    for (std::size_t i = 0; i < n; ++i) {
        const std::uint32_t ri = rank_[i];
        float best = INFINITY;
        std::uint32_t bestJ = kNone;
        grid_.forEachWithin(x[i], y[i], z[i], radius2, [&](std::uint32_t j, float d2) noexcept {
            const std::uint32_t rj = rank_[j];
            if (rj < ri && (d2 < best || (d2 == best && rj < rank_[bestJ]))) {
                best = d2;
                bestJ = j;
            }
        });
        if (bestJ == kNone && ri > 0 && static_cast<double>(rho_[i]) >= params_.rhoMin) {
            ++result.exactDeltaScans;
            for (std::size_t r = 0; r < ri; ++r) {
                const std::uint32_t j = order_[r];
                const float d2 = squaredDistance(x[i], y[i], z[i], x[j], y[j], z[j]);
                if (d2 < best) {
                    best = d2;
                    bestJ = j;
                }
            }
        }
        denser_[i] = bestJ;
        delta_[i] = bestJ == kNone ? INFINITY : std::sqrt(best);
    }
    {
        // The densest point: its largest distance to any point.
        const std::uint32_t top = order_[0];
        float far2 = 0.0f;
        for (std::size_t j = 0; j < n; ++j) {
            far2 = std::max(far2, squaredDistance(x[top], y[top], z[top], x[j], y[j], z[j]));
        }
        delta_[top] = std::sqrt(far2);
    }
    // Algorithm 1: centres, then every point in order of decreasing density.
    std::uint32_t clusters = 0;
    for (std::size_t r = 0; r < n; ++r) {
        const std::uint32_t i = order_[r];
        const bool centre = static_cast<double>(rho_[i]) >= params_.rhoMin &&
                            static_cast<double>(delta_[i]) >= params_.deltaMin_mm;
        if (centre && clusters < params_.maxClusters) {
            labels[i] = static_cast<std::int32_t>(clusters++);
            continue;
        }
        if (centre) ++result.centresDropped;
        const std::uint32_t j = denser_[i];
        labels[i] = j == kNone ? kNoCluster : labels[j];
        if (labels[i] == kNoCluster) ++result.outliers;
    }
    result.clusterCount = clusters;
    return result;
}

}  // namespace pickline::clustering
