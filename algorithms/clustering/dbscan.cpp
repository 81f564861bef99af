#include "algorithms/clustering/dbscan.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>

#include "algorithms/clustering/distance_lanes.hpp"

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
constexpr std::uint8_t kOwnCell = 13;  // block offset of dx = dy = dz = 0

// Per set of occupied octants (GridIndex::cellSides), the block offsets some point of the cell
// faces: the union of those octants' masks.
constexpr std::uint32_t facingMask(unsigned sides) {
    std::uint32_t m = 0;
    for (unsigned o = 0; o < 8; ++o) {
        if (((sides >> o) & 1u) != 0) m |= octantMask(o);
    }
    return m;
}
constexpr std::array<std::uint32_t, 256> makeFacingMasks() {
    std::array<std::uint32_t, 256> masks{};
    for (unsigned s = 0; s < 256; ++s) masks[s] = facingMask(s);
    return masks;
}
constexpr std::array<std::uint32_t, 256> kFacingMasks = makeFacingMasks();

// The vector kernel's per-slot byte: GridIndex::sortedSide in the low bits, the core flag above.
constexpr unsigned kSideBits = 7;
constexpr unsigned kCoreFlag = 8;

// Label lanes past the last point: never kNoise, so the expansion's lanes never take them.
constexpr std::int32_t kPaddingLabel = std::numeric_limits<std::int32_t>::max();

// The halves of its cell a point is in (bit 0: upper half in x, bit 1: in y, bit 2: in z).
unsigned sideOf(const GridIndex& grid, float qx, float qy, float qz) noexcept {
    return (grid.fractionInCell(qx) < 0.5 ? 0u : 1u) | (grid.fractionInCell(qy) < 0.5 ? 0u : 2u) |
           (grid.fractionInCell(qz) < 0.5 ? 0u : 4u);
}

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
    auto slotLabel = arena.allocate<std::int32_t>(maxPoints + lanes::kLanes - 1, "dbscan.slot_label");
    if (!slotLabel) return std::unexpected(slotLabel.error());
    auto slotCore = arena.allocate<std::uint8_t>(maxPoints, "dbscan.slot_core");
    if (!slotCore) return std::unexpected(slotCore.error());
    slotLabel_ = *slotLabel;
    slotCore_ = *slotCore;
    maxPoints_ = maxPoints;
    return {};
}

void Dbscan::prepareBlocks() noexcept {
    const std::size_t cells = grid_.cellCount();
    for (std::uint32_t c = 0; c < cells; ++c) {
        std::uint32_t* b = &block_[std::size_t{27} * c];
        std::uint8_t* code = &blockCode_[std::size_t{27} * c];
        blockSize_[c] = static_cast<std::uint8_t>(grid_.blockCells(c, b, code));
    }
}

// The blocks of the vector kernel: each pair of neighbouring cells looked up once (from its
// earlier cell) and entered in both blocks, and only the pairs that face each other: a point p of
// cell c can have a neighbour q in cell d only when d is on p's side of c and c is on q's side of
// d (kCellPerEps), so a pair where no point of c faces d, or no point of d faces c, holds no
// neighbours and is left out (the offsets no point of c faces are not even looked up). Entries
// are in no particular order, which the vector kernel's results do not depend on (see
// vectorPasses).
void Dbscan::prepareBlocksFromPairs() noexcept {
    const auto cells = static_cast<std::uint32_t>(grid_.cellCount());
    const std::uint8_t* sides = grid_.cellSides();
    std::uint32_t* blocks = block_.data();
    std::uint8_t* codes = blockCode_.data();
    std::uint8_t* sizes = blockSize_.data();
    for (std::uint32_t c = 0; c < cells; ++c) {
        blocks[std::size_t{27} * c] = c;
        codes[std::size_t{27} * c] = kOwnCell;
        sizes[c] = 1;
    }
    grid_.forEachForwardPair(
        [&](std::uint32_t c) noexcept { return kFacingMasks[sides[c]]; },
        [&](std::uint32_t c, std::uint32_t d, std::uint8_t offset) noexcept {
            const auto back = static_cast<std::uint8_t>(26 - offset);
            if (((kFacingMasks[sides[d]] >> back) & 1u) == 0) return;
            const std::size_t atC = std::size_t{27} * c + sizes[c]++;
            blocks[atC] = d;
            codes[atC] = offset;
            const std::size_t atD = std::size_t{27} * d + sizes[d]++;
            blocks[atD] = c;
            codes[atD] = back;
        });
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
    if (params.kernel == Kernel::kVector) {
        prepareBlocksFromPairs();
    } else {
        prepareBlocks();
    }
    const float eps2 = params.eps_mm * params.eps_mm;
    // A point is core as soon as `threshold` neighbours are seen: the count stops there.
    const std::uint32_t threshold = params.core.coreThreshold(params.minPts);
    DbscanResult result;
    if (params.kernel == Kernel::kVector) {
        result.clusterCount = vectorPasses(n, eps2, threshold, labels, result);
        return result;
    }
    result.clusterCount = scalarPasses(cloud, eps2, threshold, labels, result);
    for (std::size_t i = 0; i < n; ++i) {
        if (labels[i] == kNoise) ++result.noisePoints;
    }
    return result;
}

std::uint32_t Dbscan::scalarPasses(const PointCloud& cloud, float eps2, std::uint32_t threshold,
                                   std::span<std::int32_t> labels, DbscanResult& result) noexcept {
    const std::size_t n = cloud.size();
    const float* x = cloud.x();
    const float* y = cloud.y();
    const float* z = cloud.z();
    const float* sx = grid_.sortedX();
    const float* sy = grid_.sortedY();
    const float* sz = grid_.sortedZ();
    const std::uint32_t* sortedIndex = grid_.sortedIndex();
    const std::size_t cells = grid_.cellCount();
    // The block cells that can hold neighbours of a point, by the halves of its cell it is in.
    const auto sideMask = [&](float qx, float qy, float qz) noexcept {
        return kOctantMasks[sideOf(grid_, qx, qy, qz)];
    };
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
    return static_cast<std::uint32_t>(clusters);
}

// The vector kernel's two passes are separate functions, each with its own registers.
std::uint32_t Dbscan::vectorPasses(std::size_t n, float eps2, std::uint32_t threshold,
                                   std::span<std::int32_t> labels, DbscanResult& result) noexcept {
    result.corePoints = vectorCore(n, eps2, threshold);
    return vectorExpansion(n, eps2, labels, result);
}

std::uint32_t Dbscan::vectorCore(std::size_t n, float eps2, std::uint32_t threshold) noexcept {
    // Plain pointers: the stores below cannot alias the grid's members then.
    const float* sx = grid_.sortedX();
    const float* sy = grid_.sortedY();
    const float* sz = grid_.sortedZ();
    const std::uint32_t* start = grid_.cellStarts();
    const std::uint8_t* slotSide = grid_.sortedSide();
    std::uint32_t* blocks = block_.data();
    std::uint8_t* codes = blockCode_.data();
    std::uint8_t* blockSizes = blockSize_.data();
    std::uint32_t* unlabelled = unlabelled_.data();
    std::int32_t* slotLabel = slotLabel_.data();
    std::uint8_t* slotCore = slotCore_.data();
    const auto cells = static_cast<std::uint32_t>(grid_.cellCount());
    // Core points. The own cell first (it holds most neighbours), each pair of its points tested
    // once: point s against the points after it, four a lane, the hits added to s's count and,
    // lane by lane, to theirs (the counts kept in slotLabel's lanes until the labels start). Then
    // the other cells of the block on the point's side, until the threshold is met. The verdict
    // does not depend on the order.
    std::int32_t* ownCount = slotLabel;
    for (std::size_t s = 0; s < n + lanes::kLanes - 1; ++s) ownCount[s] = 0;
    std::uint32_t corePoints = 0;
    for (std::uint32_t c = 0; c < cells; ++c) {
        const std::uint32_t begin = start[c];
        const std::uint32_t end = start[c + 1];
        unlabelled[c] = end - begin;
        const std::uint32_t* b = blocks + std::size_t{27} * c;
        const std::uint8_t* code = codes + std::size_t{27} * c;
        const std::uint32_t blockSize = blockSizes[c];
        for (std::uint32_t s = begin; s < end; ++s) {
            // The point itself and (already in) the points before it, then the points after it.
            auto count = static_cast<std::uint32_t>(ownCount[s] + 1);
            if (s + 1 < end) {
                const lanes::Query q(sx[s], sy[s], sz[s], eps2);
                lanes::Int4 own = lanes::broadcast(0);
                for (std::uint32_t t = s + 1; t < end; t += lanes::kLanes) {
                    const lanes::Int4 hit = lanes::within(q, sx, sy, sz, t) & lanes::before(t, end);
                    own -= hit;  // all ones is -1
                    lanes::store(ownCount + t, lanes::load(ownCount + t) - hit);
                }
                count += static_cast<std::uint32_t>(lanes::sum(own));
            }
            if (count < threshold && blockSize > 1) {
                const lanes::Query q(sx[s], sy[s], sz[s], eps2);
                const std::uint32_t mask = kOctantMasks[slotSide[s]];
                for (std::uint32_t k = 1; k < blockSize && count < threshold; ++k) {  // 0: own
                    if (((mask >> code[k]) & 1u) == 0) continue;
                    count += lanes::countWithin(q, sx, sy, sz, start[b[k]], start[b[k] + 1]);
                }
            }
            const bool core = count >= threshold;
            // The expansion's one byte per slot: its cell halves, and whether it is core.
            slotCore[s] = static_cast<std::uint8_t>(slotSide[s] | (core ? kCoreFlag : 0u));
            corePoints += core ? 1u : 0u;
        }
    }
    return corePoints;
}

std::uint32_t Dbscan::vectorExpansion(std::size_t n, float eps2, std::span<std::int32_t> labels,
                                      DbscanResult& result) noexcept {
    // Plain pointers: the stores below cannot alias the grid's members then.
    const float* sx = grid_.sortedX();
    const float* sy = grid_.sortedY();
    const float* sz = grid_.sortedZ();
    const std::uint32_t* start = grid_.cellStarts();
    const std::uint32_t* slotCell = grid_.sortedCell();
    const std::uint32_t* slotOf = grid_.pointSlot();
    std::uint32_t* blocks = block_.data();
    std::uint8_t* codes = blockCode_.data();
    std::uint8_t* blockSizes = blockSize_.data();
    std::uint32_t* unlabelled = unlabelled_.data();
    std::int32_t* slotLabel = slotLabel_.data();
    const std::uint8_t* slotCore = slotCore_.data();
    std::uint32_t* queue = queue_.data();
    for (std::size_t s = 0; s < n; ++s) slotLabel[s] = kNoise;
    for (std::size_t k = 0; k < lanes::kLanes - 1; ++k) slotLabel[n + k] = kPaddingLabel;
    // Expansion: seeds by index as in the scalar form, a run's unlabelled neighbours found four
    // at a time. The order in which one cluster's points are reached (blocks in any order) does
    // not change the labels: a cluster takes every core point density-connected to its seed and
    // every border point next to one of them that no earlier cluster took, whatever the order.
    // Lanes past a run's end read the points after it (the next cells, then the padding, whose
    // labels are never kNoise): a hit there is a neighbour all the same, and is taken as one
    // (its own cell's count of unlabelled points goes down).
    const lanes::Int4 noise = lanes::broadcast(kNoise);
    std::int32_t clusters = 0;
    for (std::uint32_t i = 0; i < n; ++i) {
        const std::uint32_t seed = slotOf[i];
        if (slotLabel[seed] != kNoise || (slotCore[seed] & kCoreFlag) == 0) continue;
        const std::int32_t id = clusters++;
        slotLabel[seed] = id;
        --unlabelled[slotCell[seed]];
        std::uint32_t head = 0;
        std::uint32_t tail = 0;
        queue[tail++] = seed;
        while (head < tail) {
            const std::uint32_t p = queue[head++];
            const std::uint32_t home = slotCell[p];
            std::uint32_t* b = blocks + std::size_t{27} * home;
            std::uint8_t* code = codes + std::size_t{27} * home;
            std::uint32_t blockSize = blockSizes[home];
            const std::uint32_t mask = kOctantMasks[slotCore[p] & kSideBits];
            const lanes::Query q(sx[p], sy[p], sz[p], eps2);
            for (std::uint32_t k = 0; k < blockSize; ++k) {
                if (((mask >> code[k]) & 1u) == 0) continue;
                const std::uint32_t near = b[k];
                // A cell with every point labelled stays so: it leaves the block (the last
                // entry takes its place, met next), and the cell's later points do not meet it.
                if (unlabelled[near] == 0) {
                    --blockSize;
                    b[k] = b[blockSize];
                    code[k] = code[blockSize];
                    --k;
                    continue;
                }
                const std::uint32_t end = start[near + 1];
                for (std::uint32_t t = start[near]; t < end; t += lanes::kLanes) {
                    unsigned hits = lanes::bits(lanes::within(q, sx, sy, sz, t) &
                                                (lanes::load(slotLabel + t) == noise));
                    if (hits == 0) continue;
                    do {
                        const std::uint32_t s = t + static_cast<std::uint32_t>(std::countr_zero(hits));
                        hits &= hits - 1;
                        slotLabel[s] = id;
                        --unlabelled[slotCell[s]];
                        if ((slotCore[s] & kCoreFlag) != 0) queue[tail++] = s;  // at most once
                    } while (hits != 0);
                    if (unlabelled[near] == 0) break;
                }
            }
            blockSizes[home] = static_cast<std::uint8_t>(blockSize);
        }
    }
    std::uint32_t noisePoints = 0;
    for (std::uint32_t i = 0; i < n; ++i) {
        const std::int32_t label = slotLabel[slotOf[i]];
        labels[i] = label;
        noisePoints += label == kNoise ? 1u : 0u;
    }
    result.noisePoints = noisePoints;
    return static_cast<std::uint32_t>(clusters);
}

}  // namespace pickline::clustering
