#include "algorithms/clustering/dbscan.hpp"

#include <cmath>

namespace pickline::clustering {

Status Dbscan::configure(std::size_t maxPoints, Arena& arena) noexcept {
    PICKLINE_TRY(grid_.configure(maxPoints, arena));
    auto core = arena.allocate<std::uint8_t>(maxPoints, "dbscan.core");
    if (!core) return std::unexpected(core.error());
    auto queue = arena.allocate<std::uint32_t>(maxPoints, "dbscan.queue");
    if (!queue) return std::unexpected(queue.error());
    core_ = *core;
    queue_ = *queue;
    maxPoints_ = maxPoints;
    return {};
}

Expected<DbscanResult> Dbscan::process(const PointCloud& cloud, const DbscanParams& params,
                                       std::span<std::int32_t> labels) noexcept {
    const std::size_t n = cloud.size();
    if (labels.size() < n) {
        return PICKLINE_FAIL(ErrorCode::kCapacity, "dbscan: %zu labels for %zu points",
                             labels.size(), n);
    }
    if (!(params.eps_mm > 0.0f) || !std::isfinite(params.eps_mm)) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange, "dbscan: eps %g mm must be positive",
                             static_cast<double>(params.eps_mm));
    }
    const float cell = params.eps_mm > GridIndex::kMinCellSize_mm ? params.eps_mm
                                                                  : GridIndex::kMinCellSize_mm;
    PICKLINE_TRY(grid_.build(cloud, cell));
    const float eps2 = params.eps_mm * params.eps_mm;
    const float* x = cloud.x();
    const float* y = cloud.y();
    const float* z = cloud.z();
    DbscanResult result;
    for (std::size_t i = 0; i < n; ++i) {
        const std::uint32_t count = grid_.countWithin(x[i], y[i], z[i], eps2);
        core_[i] = params.core.isCore(count, params.minPts) ? 1 : 0;
        result.corePoints += core_[i];
    }
    const auto forEach = [&](std::uint32_t p, auto&& visit) noexcept {
        grid_.forEachWithin(x[p], y[p], z[p], eps2,
                            [&](std::uint32_t q, float) noexcept { visit(q); });
    };
    result.clusterCount = detail::expandClusters(static_cast<std::uint32_t>(n), core_.data(),
                                                 labels.data(), queue_.data(), forEach);
    for (std::size_t i = 0; i < n; ++i) {
        if (labels[i] == kNoise) ++result.noisePoints;
    }
    return result;
}

}  // namespace pickline::clustering
