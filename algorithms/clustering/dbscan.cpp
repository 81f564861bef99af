#include "algorithms/clustering/dbscan.hpp"

#include <cmath>

namespace pickline::clustering {

Status Dbscan::configure(std::size_t maxPoints, Arena& arena) noexcept {
    PICKLINE_TRY(grid_.configure(maxPoints, arena));
    auto core = arena.allocate<std::uint8_t>(maxPoints, "dbscan.core");
    if (!core) return std::unexpected(core.error());
    auto queue = arena.allocate<std::uint32_t>(maxPoints, "dbscan.queue");
    if (!queue) return std::unexpected(queue.error());
    auto block = arena.allocate<std::uint32_t>(maxPoints * 27, "dbscan.cell_blocks");
    if (!block) return std::unexpected(block.error());
    auto blockSize = arena.allocate<std::uint8_t>(maxPoints, "dbscan.cell_block_sizes");
    if (!blockSize) return std::unexpected(blockSize.error());
    core_ = *core;
    queue_ = *queue;
    block_ = *block;
    blockSize_ = *blockSize;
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
    const float* sx = grid_.sortedX();
    const float* sy = grid_.sortedY();
    const float* sz = grid_.sortedZ();
    const std::uint32_t* sortedIndex = grid_.sortedIndex();
    const std::size_t cells = grid_.cellCount();
    for (std::uint32_t c = 0; c < cells; ++c) {
        blockSize_[c] = static_cast<std::uint8_t>(grid_.blockCells(c, &block_[std::size_t{27} * c]));
    }
    // The points within eps of (qx, qy, qz), a point of cell c: the same points, distances and
    // order as grid_.forEachWithin, without its 27 hash lookups per query.
    const auto scanBlock = [&](std::uint32_t c, float qx, float qy, float qz, auto&& visit) noexcept {
        const std::uint32_t* b = &block_[std::size_t{27} * c];
        for (std::uint32_t k = 0; k < blockSize_[c]; ++k) {
            const std::uint32_t end = grid_.cellEnd(b[k]);
            for (std::uint32_t s = grid_.cellBegin(b[k]); s < end; ++s) {
                if (squaredDistance(qx, qy, qz, sx[s], sy[s], sz[s]) <= eps2) visit(sortedIndex[s]);
            }
        }
    };
    // A point is core as soon as `threshold` neighbours are seen: the count stops there.
    const std::uint32_t threshold = params.core.coreThreshold(params.minPts);
    DbscanResult result;
    for (std::uint32_t c = 0; c < cells; ++c) {
        const std::uint32_t* b = &block_[std::size_t{27} * c];
        const std::uint32_t blockSize = blockSize_[c];
        const std::uint32_t end = grid_.cellEnd(c);
        for (std::uint32_t s = grid_.cellBegin(c); s < end; ++s) {
            const float qx = sx[s], qy = sy[s], qz = sz[s];
            std::uint32_t count = 0;
            for (std::uint32_t k = 0; k < blockSize && count < threshold; ++k) {
                const std::uint32_t runEnd = grid_.cellEnd(b[k]);
                for (std::uint32_t t = grid_.cellBegin(b[k]); t < runEnd; ++t) {
                    count += squaredDistance(qx, qy, qz, sx[t], sy[t], sz[t]) <= eps2 ? 1u : 0u;
                }
            }
            const std::uint32_t i = sortedIndex[s];
            core_[i] = count >= threshold ? 1 : 0;
            result.corePoints += core_[i];
        }
    }
    const auto forEach = [&](std::uint32_t p, auto&& visit) noexcept {
        scanBlock(grid_.cellOfPoint(p), x[p], y[p], z[p], visit);
    };
    result.clusterCount = detail::expandClusters(static_cast<std::uint32_t>(n), core_.data(),
                                                 labels.data(), queue_.data(), forEach);
    for (std::size_t i = 0; i < n; ++i) {
        if (labels[i] == kNoise) ++result.noisePoints;
    }
    return result;
}

}  // namespace pickline::clustering
