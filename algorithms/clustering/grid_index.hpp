// A uniform 3D grid over a point cloud: integer cell coordinates, points counting-sorted into
// cells (cells in order of first appearance, points within a cell in index order), and an
// open-addressing hash table from cell coordinates to the cell's run of points. No pointer trees,
// no allocation per build or query; the sorted coordinates are kept as SoA float arrays.
//
// Queries:
//   - forEachWithin: every point whose squaredDistance to q is <= radius2, visiting the 27 cells
//     around q; requires sqrt(radius2) <= cellSize_mm. Exact: points are binned with a cell a
//     little larger than cellSize_mm (1 + 2^-10), so rounding can never put a point within the
//     radius two cells away.
//   - nearest: the k nearest other points of point i, expanding cubic shells of cells until no
//     unseen point can be nearer than the current k-th (a conservative bound), so the k distances
//     equal a brute-force scan bit for bit.
//
// Reused by the litchi adaptive DBSCAN, and by Euclidean clustering and density peaks.
#pragma once

#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>

#include "algorithms/clustering/squared_distance.hpp"
#include "algorithms/core/arena.hpp"
#include "algorithms/core/error.hpp"
#include "algorithms/core/point_cloud.hpp"

namespace pickline::clustering {

// Cell keys: the three cell coordinates in 21 bits each, offset to be non-negative.
namespace grid_keys {

inline constexpr std::int32_t kMaxCellCoordinate = (1 << 20) - 1;
inline constexpr std::uint32_t kCoordinateOffset = 1u << 20;
inline constexpr std::uint64_t kSlotHash = 0x9E3779B97F4A7C15ull;  // Fibonacci hashing of keys

inline std::uint64_t packKey(std::int32_t cx, std::int32_t cy, std::int32_t cz) noexcept {
    const auto ux = static_cast<std::uint64_t>(static_cast<std::uint32_t>(cx) + kCoordinateOffset);
    const auto uy = static_cast<std::uint64_t>(static_cast<std::uint32_t>(cy) + kCoordinateOffset);
    const auto uz = static_cast<std::uint64_t>(static_cast<std::uint32_t>(cz) + kCoordinateOffset);
    return (ux << 42) | (uy << 21) | uz;
}

inline bool inCoordinateRange(std::int32_t c) noexcept {
    return c >= -kMaxCellCoordinate && c <= kMaxCellCoordinate;
}

// packKey(cx + dx, cy + dy, cz + dz) - packKey(cx, cy, cz) for the block offsets in (dz, dy, dx)
// order, modulo 2^64 (exact while every coordinate involved is in range).
constexpr std::array<std::uint64_t, 27> makeBlockKeyOffsets() noexcept {
    std::array<std::uint64_t, 27> offsets{};
    std::size_t k = 0;
    for (std::int64_t dz = -1; dz <= 1; ++dz) {
        for (std::int64_t dy = -1; dy <= 1; ++dy) {
            for (std::int64_t dx = -1; dx <= 1; ++dx) {
                offsets[k++] = static_cast<std::uint64_t>(dx * (std::int64_t{1} << 42) +
                                                          dy * (std::int64_t{1} << 21) + dz);
            }
        }
    }
    return offsets;
}
inline constexpr std::array<std::uint64_t, 27> kBlockKeyOffsets = makeBlockKeyOffsets();

}  // namespace grid_keys

class GridIndex {
public:
    static constexpr std::uint32_t kNone = 0xFFFFFFFFu;
    // Cell coordinates are packed in 21 bits each: |coordinate / cell| must stay below 2^20.
    static constexpr std::int32_t kMaxCellCoordinate = grid_keys::kMaxCellCoordinate;
    static constexpr float kMinCellSize_mm = 1e-3f;

    // Carves room for up to `maxPoints` points and as many cells, with a hash table of at least
    // twice that many slots.
    Status configure(std::size_t maxPoints, Arena& arena) noexcept;

    // Indexes the first `count` points of x/y/z (mm) with cells of `cellSize_mm`. Fails on more
    // points than configured, a non-finite coordinate, a cell size below kMinCellSize_mm, or a
    // cloud too far out for 21-bit cell coordinates. The arrays must outlive the queries.
    Status build(const float* x, const float* y, const float* z, std::size_t count,
                 float cellSize_mm) noexcept;
    Status build(const PointCloud& cloud, float cellSize_mm) noexcept {
        return build(cloud.x(), cloud.y(), cloud.z(), cloud.size(), cellSize_mm);
    }

    std::size_t size() const noexcept { return count_; }
    std::size_t capacity() const noexcept { return maxPoints_; }
    std::size_t cellCount() const noexcept { return cellCount_; }
    float cellSize_mm() const noexcept { return cellSize_mm_; }
    const float* x() const noexcept { return x_; }
    const float* y() const noexcept { return y_; }
    const float* z() const noexcept { return z_; }

    // Calls fn(index, d2) for every point (original index) with d2 = squaredDistance(q, p) <=
    // radius2, the query point itself included when it is in the cloud. Order: cells by
    // (dz, dy, dx), points within a cell by index. Precondition: sqrt(radius2) <= cellSize_mm().
    template <typename Fn>
    void forEachWithin(float qx, float qy, float qz, float radius2, Fn&& fn) const noexcept {
        const std::int32_t cx = cellCoordinate(qx);
        const std::int32_t cy = cellCoordinate(qy);
        const std::int32_t cz = cellCoordinate(qz);
        for (std::int32_t dz = -1; dz <= 1; ++dz) {
            for (std::int32_t dy = -1; dy <= 1; ++dy) {
                for (std::int32_t dx = -1; dx <= 1; ++dx) {
                    const std::uint32_t cell = findCell(cx + dx, cy + dy, cz + dz);
                    if (cell == kNone) continue;
                    for (std::uint32_t s = cellStart_[cell]; s < cellStart_[cell + 1]; ++s) {
                        const float d2 = squaredDistance(qx, qy, qz, sx_[s], sy_[s], sz_[s]);
                        if (d2 <= radius2) fn(sortedIndex_[s], d2);
                    }
                }
            }
        }
    }

    // Points within the radius (see forEachWithin), the query point included if in the cloud.
    std::uint32_t countWithin(float qx, float qy, float qz, float radius2) const noexcept {
        std::uint32_t n = 0;
        forEachWithin(qx, qy, qz, radius2, [&n](std::uint32_t, float) noexcept { ++n; });
        return n;
    }

    // Cell-level access, for queries that share the block of cells around one cell (DBSCAN asks
    // the same 27 cells for every point of a cell): the cell of point i, a cell's run [cellBegin,
    // cellEnd) of the sorted arrays, and the occupied cells of the 3x3x3 block around a cell in
    // forEachWithin's order (dz, dy, dx), so that a scan of those runs meets the same points with
    // the same squared distances in the same order.
    std::uint32_t cellOfPoint(std::uint32_t i) const noexcept { return pointCell_[i]; }
    std::uint32_t cellBegin(std::uint32_t cell) const noexcept { return cellStart_[cell]; }
    std::uint32_t cellEnd(std::uint32_t cell) const noexcept { return cellStart_[cell + 1]; }
    // Writes up to 27 cell ids into `out`; returns how many. With `offsets`, also each one's
    // block offset (dx + 1) + 3 (dy + 1) + 9 (dz + 1), 0..26.
    std::uint32_t blockCells(std::uint32_t cell, std::uint32_t* out,
                             std::uint8_t* offsets = nullptr) const noexcept;
    // The occupied cells among the 13 of the block that come after `cell` in (dz, dy, dx) order
    // (each neighbouring pair of cells is met once from its earlier side), with their block
    // offsets 14..26 into `offsets`; returns how many. Only the offsets whose bit is set in
    // `wanted` (bit b for block offset b) are looked up.
    std::uint32_t forwardCells(std::uint32_t cell, std::uint32_t* out, std::uint8_t* offsets,
                               std::uint32_t wanted = kAllOffsets) const noexcept;
    static constexpr std::uint32_t kAllOffsets = (1u << 27) - 1;
    static constexpr std::uint32_t kForwardOffsets = kAllOffsets & ~((1u << 14) - 1);  // 14..26
    // forwardCells for every cell at once: fn(c, d, offset) for each occupied cell d at a forward
    // block offset (14..26) of cell c whose bit is set in wanted(c), cells c in order, each c's
    // offsets in increasing order.
    template <typename Wanted, typename Fn>
    void forEachForwardPair(Wanted&& wanted, Fn&& fn) const noexcept {
        const std::uint32_t* slotCell = slotCell_.data();
        const std::uint64_t* slotKey = slotKey_.data();
        const unsigned shift = 64u - tableBits_;
        const std::size_t mask = (std::size_t{1} << tableBits_) - 1;
        // Every cell's neighbours in coordinate range (all but clouds at the range's ends): each
        // neighbour's key is its cell's plus a constant offset.
        const bool interior = grid_keys::inCoordinateRange(minCell_[0] - 1) &&
                              grid_keys::inCoordinateRange(maxCell_[0] + 1) &&
                              grid_keys::inCoordinateRange(minCell_[1] - 1) &&
                              grid_keys::inCoordinateRange(maxCell_[1] + 1) &&
                              grid_keys::inCoordinateRange(minCell_[2] - 1) &&
                              grid_keys::inCoordinateRange(maxCell_[2] + 1);
        const auto cells = static_cast<std::uint32_t>(cellCount_);
        for (std::uint32_t c = 0; c < cells; ++c) {
            const std::uint32_t bits = wanted(c) & kForwardOffsets;
            if (bits == 0) continue;
            if (!interior) {
                std::uint32_t found[13];
                std::uint8_t offsets[13];
                const std::uint32_t m = blockRange(c, bits, found, offsets);
                for (std::uint32_t k = 0; k < m; ++k) fn(c, found[k], offsets[k]);
                continue;
            }
            const std::uint64_t key = grid_keys::packKey(cellX_[c], cellY_[c], cellZ_[c]);
            for (std::uint32_t left = bits; left != 0; left &= left - 1) {
                const auto b = static_cast<unsigned>(std::countr_zero(left));
                const std::uint64_t k = key + grid_keys::kBlockKeyOffsets[b];
                for (std::size_t s = static_cast<std::size_t>((k * grid_keys::kSlotHash) >> shift);;
                     s = (s + 1) & mask) {
                    const std::uint32_t d = slotCell[s];
                    if (d == kNone) break;
                    if (slotKey[s] == k) {
                        fn(c, d, static_cast<std::uint8_t>(b));
                        break;
                    }
                }
            }
        }
    }
    // cellBegin(c) = cellStarts()[c], cellEnd(c) = cellStarts()[c + 1].
    const std::uint32_t* cellStarts() const noexcept { return cellStart_.data(); }
    const float* sortedX() const noexcept { return sx_.data(); }
    const float* sortedY() const noexcept { return sy_.data(); }
    const float* sortedZ() const noexcept { return sz_.data(); }
    const std::uint32_t* sortedIndex() const noexcept { return sortedIndex_.data(); }
    // Per sorted point, the halves of its cell it lies in: bit 0 set when fractionInCell(x) >=
    // 0.5, bit 1 for y, bit 2 for z (the side whose neighbouring cells are nearer).
    const std::uint8_t* sortedSide() const noexcept { return sortedSide_.data(); }
    // Per sorted point, its cell (cellOfPoint in sorted order); per original point, its sorted
    // slot (the inverse of sortedIndex).
    const std::uint32_t* sortedCell() const noexcept { return sortedCell_.data(); }
    const std::uint32_t* pointSlot() const noexcept { return pointSlot_.data(); }
    // Per cell, the halves its points lie in: bit (sortedSide of the point) set for each of its
    // points, so bit o for octant o (bit 0 of o: upper half in x, bit 1: in y, bit 2: in z).
    const std::uint8_t* cellSides() const noexcept { return cellSides_.data(); }

    // The k nearest points to point i other than i itself: squared distances ascending into
    // d2[0..), their indices into index[0..) (ties in the order met). Returns how many were
    // found: k, or size() - 1 when the cloud is smaller. Both arrays must hold k entries.
    std::size_t nearest(std::uint32_t i, std::size_t k, float* d2, std::uint32_t* index) const noexcept;

    // The cell coordinate of one axis value (same rounding for points and queries).
    std::int32_t cellCoordinate(float v) const noexcept;

    // The cell holding cell coordinates (cx, cy, cz), or kNone (Euclidean clustering keeps
    // per-cell state through it and the cell-level access above).
    std::uint32_t cellAt(std::int32_t cx, std::int32_t cy, std::int32_t cz) const noexcept {
        return findCell(cx, cy, cz);
    }
    // A cell's integer coordinates, and where a value lies inside its cell along one axis:
    // v / bin - floor(v / bin) in [0, 1), with the bin used by cellCoordinate.
    std::int32_t cellX(std::uint32_t cell) const noexcept { return cellX_[cell]; }
    std::int32_t cellY(std::uint32_t cell) const noexcept { return cellY_[cell]; }
    std::int32_t cellZ(std::uint32_t cell) const noexcept { return cellZ_[cell]; }
    double fractionInCell(float v) const noexcept {
        const double t = static_cast<double>(v) * invBinSize_;
        return t - std::floor(t);
    }

private:
    struct TopK;
    std::uint32_t findCell(std::int32_t cx, std::int32_t cy, std::int32_t cz) const noexcept;
    std::uint32_t findOrInsertCell(std::uint64_t key) noexcept;
    // The occupied cells at the block offsets whose bits are set in `offsetBits` (0..26), in
    // increasing offset order.
    std::uint32_t blockRange(std::uint32_t cell, std::uint32_t offsetBits, std::uint32_t* out,
                             std::uint8_t* offsets) const noexcept;
    Status firstBadPoint(const float* x, const float* y, const float* z, std::size_t count,
                         float cellSize_mm) const noexcept;
    std::size_t slotOf(std::uint64_t key) const noexcept;
    void visitCell(std::uint32_t cell, std::uint32_t i, TopK& top) const noexcept;
    void visitShell(std::int32_t cx, std::int32_t cy, std::int32_t cz, std::int32_t s,
                    std::uint32_t i, TopK& top) const noexcept;
    bool blockCoversAll(std::int32_t cx, std::int32_t cy, std::int32_t cz,
                        std::int32_t s) const noexcept;

    std::size_t maxPoints_ = 0;
    std::size_t count_ = 0;
    std::size_t cellCount_ = 0;
    float cellSize_mm_ = 0.0f;
    double binSize_mm_ = 0.0;
    double invBinSize_ = 0.0;
    const float* x_ = nullptr;
    const float* y_ = nullptr;
    const float* z_ = nullptr;
    std::int32_t minCell_[3] = {0, 0, 0};
    std::int32_t maxCell_[3] = {0, 0, 0};
    unsigned tableBits_ = 0;  // slots in use this build: 2^tableBits_ <= slotCell_.size()

    std::span<float> sx_, sy_, sz_;            // coordinates in cell order
    std::span<std::uint32_t> sortedIndex_;     // original index in cell order
    std::span<std::uint32_t> pointCell_;       // cell of each original point (build scratch)
    std::span<std::int32_t> pointX_, pointY_, pointZ_;  // cell coordinates per point (scratch)
    std::span<std::uint8_t> pointSide_;        // cell halves per point (scratch)
    std::span<std::uint8_t> sortedSide_;       // cell halves in sorted order
    std::span<std::uint32_t> sortedCell_;      // cell of each sorted point
    std::span<std::uint32_t> pointSlot_;       // sorted slot of each original point
    std::span<std::uint8_t> cellSides_;        // per cell, the octants its points occupy
    std::span<std::uint32_t> cellStart_;       // cellCount_ + 1 offsets into the sorted arrays
    std::span<std::uint32_t> cellFill_;        // build scratch
    std::span<std::int32_t> cellX_, cellY_, cellZ_;
    std::span<std::uint64_t> slotKey_;
    std::span<std::uint32_t> slotCell_;        // kNone = empty slot
};

}  // namespace pickline::clustering
