#include "algorithms/clustering/euclidean_clustering.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

#include "algorithms/clustering/distance_lanes.hpp"

namespace pickline::clustering {

namespace {

constexpr std::int32_t kUnvisited = -2;
// Grid cells 2.2 tolerances wide: a point in the upper half of its cell along an axis is at least
// 1.1 tolerances (minus float rounding, far below 10 %) from the lower neighbouring cell, so only
// 8 of the 27 cells around it can hold neighbours. The partition does not depend on the cell size
// (connected components), only the work does: fewer cells to look up for as many distances.
constexpr float kCellPerTolerance = 2.2f;

}  // namespace

Status EuclideanClustering::configure(std::size_t maxPoints, Arena& arena) noexcept {
    PICKLINE_TRY(grid_.configure(maxPoints, arena));
    auto queue = arena.allocate<std::uint32_t>(maxPoints, "euclidean_clustering.queue");
    if (!queue) return std::unexpected(queue.error());
    auto slotLabel = arena.allocate<std::int32_t>(maxPoints + lanes::kLanes - 1,
                                                  "euclidean_clustering.slot_label");
    if (!slotLabel) return std::unexpected(slotLabel.error());
    auto left = arena.allocate<std::uint32_t>(maxPoints, "euclidean_clustering.cell_left");
    if (!left) return std::unexpected(left.error());
    auto block = arena.allocate<std::uint32_t>(maxPoints * 27, "euclidean_clustering.cell_blocks");
    if (!block) return std::unexpected(block.error());
    auto blockSize = arena.allocate<std::uint8_t>(maxPoints, "euclidean_clustering.cell_block_sizes");
    if (!blockSize) return std::unexpected(blockSize.error());
    block_ = *block;
    blockSize_ = *blockSize;
    queue_ = *queue;
    slotLabel_ = *slotLabel;
    cellLeft_ = *left;
    maxPoints_ = maxPoints;
    return {};
}

// Labels every unvisited slot of the 27 cells around slot p within the tolerance, queueing it
// (the cells from the block of p's cell, in the grid's (dz, dy, dx) order).
// Cells with nothing left unvisited are skipped without touching their points.
const std::uint32_t* EuclideanClustering::blockOf(std::uint32_t cell) noexcept {
    std::uint32_t* block = &block_[std::size_t{27} * cell];
    if (blockSize_[cell] == kBlockUnknown) {
        blockSize_[cell] = static_cast<std::uint8_t>(grid_.blockCells(cell, block));
    }
    return block;
}

std::uint32_t EuclideanClustering::grow(std::uint32_t p, std::int32_t id, float within2,
                                        std::uint32_t tail) noexcept {
    const float* sx = grid_.sortedX();
    const float* sy = grid_.sortedY();
    const float* sz = grid_.sortedZ();
    const float qx = sx[p];
    const float qy = sy[p];
    const float qz = sz[p];
    const std::uint32_t home = grid_.sortedCell()[p];
    const std::uint32_t* block = blockOf(home);
    // Cells are kCellPerTolerance tolerances wide, so a neighbour of q lies in q's cell or, along
    // each axis, in the one neighbouring cell on the side of the cell's half that q is in: the
    // cell on the other side starts more than a tolerance away (see kCellPerTolerance).
    const int sideX = grid_.fractionInCell(qx) < 0.5 ? -1 : 1;
    const int sideY = grid_.fractionInCell(qy) < 0.5 ? -1 : 1;
    const int sideZ = grid_.fractionInCell(qz) < 0.5 ? -1 : 1;
    const std::int32_t hx = grid_.cellX(home), hy = grid_.cellY(home), hz = grid_.cellZ(home);
    for (std::uint32_t k = 0; k < blockSize_[home]; ++k) {
        const std::uint32_t cell = block[k];
        if (cellLeft_[cell] == 0) continue;
        const std::int32_t dx = grid_.cellX(cell) - hx;
        const std::int32_t dy = grid_.cellY(cell) - hy;
        const std::int32_t dz = grid_.cellZ(cell) - hz;
        if ((dx != 0 && dx != sideX) || (dy != 0 && dy != sideY) || (dz != 0 && dz != sideZ)) continue;
        const std::uint32_t end = grid_.cellEnd(cell);
        for (std::uint32_t s = grid_.cellBegin(cell); s < end; ++s) {
            if (slotLabel_[s] != kUnvisited) continue;
            if (squaredDistance(qx, qy, qz, sx[s], sy[s], sz[s]) > within2) continue;
            slotLabel_[s] = id;
            --cellLeft_[cell];
            queue_[tail++] = s;
        }
    }
    return tail;
}

// grow() with a run's points tested four at a time: the same cells in the same order, the same
// slots labelled and queued in the same order.
std::uint32_t EuclideanClustering::growLanes(std::uint32_t p, std::int32_t id, float within2,
                                             std::uint32_t tail) noexcept {
    const float* sx = grid_.sortedX();
    const float* sy = grid_.sortedY();
    const float* sz = grid_.sortedZ();
    const std::uint32_t* start = grid_.cellStarts();
    std::int32_t* slotLabel = slotLabel_.data();
    std::uint32_t* cellLeft = cellLeft_.data();
    std::uint32_t* queue = queue_.data();
    const lanes::Query q(sx[p], sy[p], sz[p], within2);
    const std::uint32_t home = grid_.sortedCell()[p];
    const std::uint32_t* block = blockOf(home);
    const std::uint32_t blockSize = blockSize_[home];
    const unsigned side = grid_.sortedSide()[p];
    const int sideX = (side & 1u) != 0 ? 1 : -1;
    const int sideY = (side & 2u) != 0 ? 1 : -1;
    const int sideZ = (side & 4u) != 0 ? 1 : -1;
    const std::int32_t hx = grid_.cellX(home), hy = grid_.cellY(home), hz = grid_.cellZ(home);
    const lanes::Int4 unvisited = lanes::broadcast(kUnvisited);
    for (std::uint32_t k = 0; k < blockSize; ++k) {
        const std::uint32_t cell = block[k];
        if (cellLeft[cell] == 0) continue;
        const std::int32_t dx = grid_.cellX(cell) - hx;
        const std::int32_t dy = grid_.cellY(cell) - hy;
        const std::int32_t dz = grid_.cellZ(cell) - hz;
        if ((dx != 0 && dx != sideX) || (dy != 0 && dy != sideY) || (dz != 0 && dz != sideZ)) continue;
        const std::uint32_t end = start[cell + 1];
        for (std::uint32_t t = start[cell]; t < end; t += lanes::kLanes) {
            unsigned hits = lanes::bits(lanes::within(q, sx, sy, sz, t) & lanes::before(t, end) &
                                        (lanes::load(slotLabel + t) == unvisited));
            if (hits == 0) continue;
            do {
                const std::uint32_t s = t + static_cast<std::uint32_t>(std::countr_zero(hits));
                hits &= hits - 1;
                slotLabel[s] = id;
                --cellLeft[cell];
                queue[tail++] = s;
            } while (hits != 0);
            if (cellLeft[cell] == 0) break;
        }
    }
    return tail;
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
    const float cell = std::max(params.tolerance_mm * kCellPerTolerance, GridIndex::kMinCellSize_mm);
    PICKLINE_TRY(grid_.build(cloud, cell));
    // d2 < tol^2 is d2 <= the largest float below tol^2.
    const float tol2 = params.tolerance_mm * params.tolerance_mm;
    const float within2 = std::nextafter(tol2, 0.0f);
    // The grid's slot of each point and cell of each slot.
    const std::uint32_t* slotOf = grid_.pointSlot();
    const std::uint32_t* slotCell = grid_.sortedCell();
    for (std::size_t s = 0; s < n; ++s) slotLabel_[s] = kUnvisited;
    for (std::uint32_t c = 0; c < grid_.cellCount(); ++c) {
        cellLeft_[c] = grid_.cellEnd(c) - grid_.cellBegin(c);
        blockSize_[c] = kBlockUnknown;
    }
    EuclideanClusteringResult result;
    std::int32_t next = 0;
    // Seeds in original index order, so cluster ids follow their lowest-index point.
    for (std::size_t i = 0; i < n; ++i) {
        const std::uint32_t seed = slotOf[i];
        if (slotLabel_[seed] != kUnvisited) continue;
        // Grow with a provisional id; the queue ends up holding the whole component.
        const std::int32_t id = next;
        slotLabel_[seed] = id;
        --cellLeft_[slotCell[seed]];
        std::uint32_t head = 0;
        std::uint32_t tail = 0;
        queue_[tail++] = seed;
        if (params.kernel == Kernel::kVector) {
            while (head < tail) tail = growLanes(queue_[head++], id, within2, tail);
        } else {
            while (head < tail) tail = grow(queue_[head++], id, within2, tail);
        }
        ++result.components;
        const bool small = tail < params.minClusterSize;
        const bool large = tail > params.maxClusterSize;
        if (small || large) {
            for (std::uint32_t k = 0; k < tail; ++k) slotLabel_[queue_[k]] = kNoise;
            result.noisePoints += tail;
            result.droppedSmall += small ? 1u : 0u;
            result.droppedLarge += large ? 1u : 0u;
            continue;
        }
        ++next;
    }
    for (std::size_t i = 0; i < n; ++i) labels[i] = slotLabel_[slotOf[i]];
    result.clusterCount = static_cast<std::uint32_t>(next);
    return result;
}

}  // namespace pickline::clustering
