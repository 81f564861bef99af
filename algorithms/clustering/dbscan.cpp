#include "algorithms/clustering/dbscan.hpp"

#include <algorithm>
#include <cmath>

namespace pickline::clustering {

namespace {

// Grid cells 2.2 Eps wide: a point in the upper half of its cell along an axis is more than Eps
// (1.1 Eps, less float rounding far below 10 %) from the lower neighbouring cell, and likewise
// for the lower half, so only the 8 cells of the 27 on its side can hold its neighbours. The
// neighbourhoods do not depend on the cell size, only the work does.
constexpr float kCellPerEps = 2.2f;

// Per octant of a cell (bit 0: upper half in x, bit 1: in y, bit 2: in z), the block offsets
// (dx + 1) + 3 (dy + 1) + 9 (dz + 1) on that side.
constexpr std::uint32_t octantMask(unsigned side) {
    std::uint32_t m = 0;
    for (int dz = -1; dz <= 1; ++dz) {
        for (int dy = -1; dy <= 1; ++dy) {
            for (int dx = -1; dx <= 1; ++dx) {
                const bool ok = (dx == 0 || dx == ((side & 1u) ? 1 : -1)) &&
                                (dy == 0 || dy == ((side & 2u) ? 1 : -1)) &&
                                (dz == 0 || dz == ((side & 4u) ? 1 : -1));
                if (ok) m |= 1u << ((dx + 1) + 3 * (dy + 1) + 9 * (dz + 1));
            }
        }
    }
    return m;
}
constexpr std::uint32_t kOctantMasks[8] = {octantMask(0), octantMask(1), octantMask(2), octantMask(3),
                                           octantMask(4), octantMask(5), octantMask(6), octantMask(7)};

}  // namespace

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
    auto blockCode = arena.allocate<std::uint8_t>(maxPoints * 27, "dbscan.cell_block_offsets");
    if (!blockCode) return std::unexpected(blockCode.error());
    blockCode_ = *blockCode;
    auto unlabelled = arena.allocate<std::uint32_t>(maxPoints, "dbscan.cell_unlabelled");
    if (!unlabelled) return std::unexpected(unlabelled.error());
    block_ = *block;
    blockSize_ = *blockSize;
    unlabelled_ = *unlabelled;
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
    const float cell = std::max(params.eps_mm * kCellPerEps, GridIndex::kMinCellSize_mm);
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
        std::uint32_t* b = &block_[std::size_t{27} * c];
        std::uint8_t* code = &blockCode_[std::size_t{27} * c];
        blockSize_[c] = static_cast<std::uint8_t>(grid_.blockCells(c, b));
        for (std::uint32_t k = 0; k < blockSize_[c]; ++k) {
            code[k] = static_cast<std::uint8_t>((grid_.cellX(b[k]) - grid_.cellX(c) + 1) +
                                                3 * (grid_.cellY(b[k]) - grid_.cellY(c) + 1) +
                                                9 * (grid_.cellZ(b[k]) - grid_.cellZ(c) + 1));
        }
    }
    // The block cells that can hold neighbours of a point, by the halves of its cell it is in.
    const auto sideMask = [&](float qx, float qy, float qz) noexcept {
        const unsigned side = (grid_.fractionInCell(qx) < 0.5 ? 0u : 1u) |
                              (grid_.fractionInCell(qy) < 0.5 ? 0u : 2u) |
                              (grid_.fractionInCell(qz) < 0.5 ? 0u : 4u);
        return kOctantMasks[side];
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
            const std::uint32_t mask = sideMask(qx, qy, qz);
            const std::uint8_t* code = &blockCode_[std::size_t{27} * c];
            std::uint32_t count = 0;
            for (std::uint32_t k = 0; k < blockSize && count < threshold; ++k) {
                if (((mask >> code[k]) & 1u) == 0) continue;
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
    // Expansion as detail::expandClusters does it (FIFO queue, a point joins the first cluster
    // that reaches it, core points are queued), over the cached blocks, skipping cells whose
    // points all carry a cluster already: they could only be visited for nothing.
    for (std::uint32_t c = 0; c < cells; ++c) unlabelled_[c] = grid_.cellEnd(c) - grid_.cellBegin(c);
    for (std::size_t i = 0; i < n; ++i) labels[i] = kNoise;
    std::int32_t clusters = 0;
    for (std::uint32_t seed = 0; seed < n; ++seed) {
        if (labels[seed] != kNoise || core_[seed] == 0) continue;
        const std::int32_t id = clusters++;
        labels[seed] = id;
        --unlabelled_[grid_.cellOfPoint(seed)];
        std::uint32_t head = 0;
        std::uint32_t tail = 0;
        queue_[tail++] = seed;
        while (head < tail) {
            const std::uint32_t p = queue_[head++];
            const std::uint32_t home = grid_.cellOfPoint(p);
            const std::uint32_t* b = &block_[std::size_t{27} * home];
            const float qx = x[p], qy = y[p], qz = z[p];
            const std::uint32_t mask = sideMask(qx, qy, qz);
            const std::uint8_t* code = &blockCode_[std::size_t{27} * home];
            for (std::uint32_t k = 0; k < blockSize_[home]; ++k) {
                const std::uint32_t near = b[k];
                if (unlabelled_[near] == 0 || ((mask >> code[k]) & 1u) == 0) continue;
                const std::uint32_t end = grid_.cellEnd(near);
                for (std::uint32_t s = grid_.cellBegin(near); s < end; ++s) {
                    const std::uint32_t q = sortedIndex[s];
                    if (labels[q] != kNoise) continue;
                    if (squaredDistance(qx, qy, qz, sx[s], sy[s], sz[s]) > eps2) continue;
                    labels[q] = id;
                    --unlabelled_[near];
                    if (core_[q] != 0) queue_[tail++] = q;  // each point is queued at most once
                }
            }
        }
    }
    result.clusterCount = static_cast<std::uint32_t>(clusters);
    for (std::size_t i = 0; i < n; ++i) {
        if (labels[i] == kNoise) ++result.noisePoints;
    }
    return result;
}

}  // namespace pickline::clustering
