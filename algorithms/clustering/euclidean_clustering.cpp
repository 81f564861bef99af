#include "algorithms/clustering/euclidean_clustering.hpp"

#include <cmath>
#include <limits>

namespace pickline::clustering {

namespace {

constexpr std::int32_t kUnvisited = -2;

}  // namespace

Status EuclideanClustering::configure(std::size_t maxPoints, Arena& arena) noexcept {
    PICKLINE_TRY(grid_.configure(maxPoints, arena));
    auto queue = arena.allocate<std::uint32_t>(maxPoints, "euclidean_clustering.queue");
    if (!queue) return std::unexpected(queue.error());
    queue_ = *queue;
    maxPoints_ = maxPoints;
    return {};
}

Expected<EuclideanClusteringResult> EuclideanClustering::process(
    const PointCloud& cloud, const EuclideanClusteringParams& params,
    std::span<std::int32_t> labels) noexcept {
    const std::size_t n = cloud.size();
    if (labels.size() < n) {
        return PICKLINE_FAIL(ErrorCode::kCapacity, "euclidean clustering: %zu labels for %zu points",
                             labels.size(), n);
    }
    if (!(params.tolerance_mm > 0.0f) || !std::isfinite(params.tolerance_mm)) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange,
                             "euclidean clustering: tolerance %g mm must be positive",
                             static_cast<double>(params.tolerance_mm));
    }
    if (params.minClusterSize > params.maxClusterSize) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange,
                             "euclidean clustering: min cluster size %u above max %u",
                             params.minClusterSize, params.maxClusterSize);
    }
    const float cell = params.tolerance_mm > GridIndex::kMinCellSize_mm ? params.tolerance_mm
                                                                        : GridIndex::kMinCellSize_mm;
    PICKLINE_TRY(grid_.build(cloud, cell));
    // d2 < tol^2 is d2 <= the largest float below tol^2.
    const float tol2 = params.tolerance_mm * params.tolerance_mm;
    const float within2 = std::nextafter(tol2, 0.0f);
    const float* x = cloud.x();
    const float* y = cloud.y();
    const float* z = cloud.z();
    for (std::size_t i = 0; i < n; ++i) labels[i] = kUnvisited;
    EuclideanClusteringResult result;
    std::int32_t next = 0;
    for (std::size_t seed = 0; seed < n; ++seed) {
        if (labels[seed] != kUnvisited) continue;
        // Grow with a provisional id; the queue ends up holding the whole component.
        const std::int32_t id = next;
        labels[seed] = id;
        std::uint32_t head = 0;
        std::uint32_t tail = 0;
        queue_[tail++] = static_cast<std::uint32_t>(seed);
        while (head < tail) {
            const std::uint32_t p = queue_[head++];
            grid_.forEachWithin(x[p], y[p], z[p], within2, [&](std::uint32_t q, float) noexcept {
                if (labels[q] != kUnvisited) return;
                labels[q] = id;
                queue_[tail++] = q;
            });
        }
        ++result.components;
        const bool small = tail < params.minClusterSize;
        const bool large = tail > params.maxClusterSize;
        if (small || large) {
            for (std::uint32_t k = 0; k < tail; ++k) labels[queue_[k]] = kNoise;
            result.noisePoints += tail;
            result.droppedSmall += small ? 1u : 0u;
            result.droppedLarge += large ? 1u : 0u;
            continue;
        }
        ++next;
    }
    result.clusterCount = static_cast<std::uint32_t>(next);
    return result;
}

}  // namespace pickline::clustering
