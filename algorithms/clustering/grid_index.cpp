#include "algorithms/clustering/grid_index.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>

#include "algorithms/clustering/distance_lanes.hpp"

namespace pickline::clustering {

namespace {

constexpr double kBinMargin = 1.0 + 1.0 / 1024.0;
// The k-th distance is certified when it is below the shell bound by this relative margin, which
// dwarfs float rounding of a squared distance (a few 2^-24).
constexpr double kCertifyMargin = 1.0 - 1e-5;
using grid_keys::kBlockKeyOffsets;
using grid_keys::kSlotHash;
using grid_keys::packKey;
// The sorted arrays are readable this far past the last point (distance_lanes.hpp).
constexpr std::size_t kLanePadding = lanes::kLanes - 1;

bool inCoordinateRange(std::int32_t c) noexcept { return grid_keys::inCoordinateRange(c); }

std::int32_t absInt(std::int32_t v) noexcept { return v < 0 ? -v : v; }

std::int32_t maxInt(std::int32_t a, std::int32_t b) noexcept { return a > b ? a : b; }

}  // namespace

// Sorted top-k of squared distances, in caller memory.
struct GridIndex::TopK {
    float* d2;
    std::uint32_t* index;
    std::size_t k;
    std::size_t found;

    void offer(float d, std::uint32_t j) noexcept {
        std::size_t pos;
        if (found < k) {
            pos = found++;
        } else if (d < d2[k - 1]) {
            pos = k - 1;
        } else {
            return;
        }
        while (pos > 0 && d2[pos - 1] > d) {
            d2[pos] = d2[pos - 1];
            index[pos] = index[pos - 1];
            --pos;
        }
        d2[pos] = d;
        index[pos] = j;
    }
};

Status GridIndex::configure(std::size_t maxPoints, Arena& arena) noexcept {
    if (maxPoints == 0 || maxPoints >= kNone / 2) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange, "grid index: capacity %zu points out of range",
                             maxPoints);
    }
    maxPoints_ = maxPoints;
    std::size_t slots = 1;
    while (slots < 2 * maxPoints) slots *= 2;
    auto sx = arena.allocate<float>(maxPoints + kLanePadding, "grid.sortedX");
    if (!sx) return std::unexpected(sx.error());
    auto sy = arena.allocate<float>(maxPoints + kLanePadding, "grid.sortedY");
    if (!sy) return std::unexpected(sy.error());
    auto sz = arena.allocate<float>(maxPoints + kLanePadding, "grid.sortedZ");
    if (!sz) return std::unexpected(sz.error());
    auto sortedIndex = arena.allocate<std::uint32_t>(maxPoints, "grid.sortedIndex");
    if (!sortedIndex) return std::unexpected(sortedIndex.error());
    auto pointCell = arena.allocate<std::uint32_t>(maxPoints, "grid.pointCell");
    if (!pointCell) return std::unexpected(pointCell.error());
    auto cellStart = arena.allocate<std::uint32_t>(maxPoints + 1, "grid.cellStart");
    if (!cellStart) return std::unexpected(cellStart.error());
    auto pointX = arena.allocate<std::int32_t>(maxPoints, "grid.pointX");
    if (!pointX) return std::unexpected(pointX.error());
    auto pointY = arena.allocate<std::int32_t>(maxPoints, "grid.pointY");
    if (!pointY) return std::unexpected(pointY.error());
    auto pointZ = arena.allocate<std::int32_t>(maxPoints, "grid.pointZ");
    if (!pointZ) return std::unexpected(pointZ.error());
    auto pointSide = arena.allocate<std::uint8_t>(maxPoints, "grid.pointSide");
    if (!pointSide) return std::unexpected(pointSide.error());
    auto sortedSide = arena.allocate<std::uint8_t>(maxPoints, "grid.sortedSide");
    if (!sortedSide) return std::unexpected(sortedSide.error());
    auto sortedCell = arena.allocate<std::uint32_t>(maxPoints, "grid.sortedCell");
    if (!sortedCell) return std::unexpected(sortedCell.error());
    auto pointSlot = arena.allocate<std::uint32_t>(maxPoints, "grid.pointSlot");
    if (!pointSlot) return std::unexpected(pointSlot.error());
    auto cellSides = arena.allocate<std::uint8_t>(maxPoints, "grid.cellSides");
    if (!cellSides) return std::unexpected(cellSides.error());
    sortedCell_ = *sortedCell;
    pointSlot_ = *pointSlot;
    cellSides_ = *cellSides;
    pointX_ = *pointX;
    pointY_ = *pointY;
    pointZ_ = *pointZ;
    pointSide_ = *pointSide;
    sortedSide_ = *sortedSide;
    auto cellFill = arena.allocate<std::uint32_t>(maxPoints, "grid.cellFill");
    if (!cellFill) return std::unexpected(cellFill.error());
    auto cellX = arena.allocate<std::int32_t>(maxPoints, "grid.cellX");
    if (!cellX) return std::unexpected(cellX.error());
    auto cellY = arena.allocate<std::int32_t>(maxPoints, "grid.cellY");
    if (!cellY) return std::unexpected(cellY.error());
    auto cellZ = arena.allocate<std::int32_t>(maxPoints, "grid.cellZ");
    if (!cellZ) return std::unexpected(cellZ.error());
    auto slotKey = arena.allocate<std::uint64_t>(slots, "grid.slotKey");
    if (!slotKey) return std::unexpected(slotKey.error());
    auto slotCell = arena.allocate<std::uint32_t>(slots, "grid.slotCell");
    if (!slotCell) return std::unexpected(slotCell.error());
    sx_ = *sx;
    sy_ = *sy;
    sz_ = *sz;
    sortedIndex_ = *sortedIndex;
    pointCell_ = *pointCell;
    cellStart_ = *cellStart;
    cellFill_ = *cellFill;
    cellX_ = *cellX;
    cellY_ = *cellY;
    cellZ_ = *cellZ;
    slotKey_ = *slotKey;
    slotCell_ = *slotCell;
    count_ = 0;
    cellCount_ = 0;
    return {};
}

std::int32_t GridIndex::cellCoordinate(float v) const noexcept {
    // Double keeps the bin boundaries exact enough for the margin argument in the header;
    // the range was checked at build, queries far outside simply find no cells.
    const double c = std::floor(static_cast<double>(v) * invBinSize_);
    if (c < -static_cast<double>(kMaxCellCoordinate) - 2.0) return -kMaxCellCoordinate - 2;
    if (c > static_cast<double>(kMaxCellCoordinate) + 2.0) return kMaxCellCoordinate + 2;
    return static_cast<std::int32_t>(c);
}

std::size_t GridIndex::slotOf(std::uint64_t key) const noexcept {
    return static_cast<std::size_t>((key * kSlotHash) >> (64u - tableBits_));
}

std::uint32_t GridIndex::findCell(std::int32_t cx, std::int32_t cy, std::int32_t cz) const noexcept {
    if (!inCoordinateRange(cx) || !inCoordinateRange(cy) || !inCoordinateRange(cz)) return kNone;
    const std::uint64_t key = packKey(cx, cy, cz);
    const std::size_t mask = (std::size_t{1} << tableBits_) - 1;
    for (std::size_t s = slotOf(key);; s = (s + 1) & mask) {
        const std::uint32_t cell = slotCell_[s];
        if (cell == kNone) return kNone;
        if (slotKey_[s] == key) return cell;
    }
}

std::uint32_t GridIndex::blockCells(std::uint32_t cell, std::uint32_t* out,
                                    std::uint8_t* offsets) const noexcept {
    return blockRange(cell, kAllOffsets, out, offsets);
}

std::uint32_t GridIndex::forwardCells(std::uint32_t cell, std::uint32_t* out, std::uint8_t* offsets,
                                      std::uint32_t wanted) const noexcept {
    return blockRange(cell, wanted & kForwardOffsets, out, offsets);
}

std::uint32_t GridIndex::blockRange(std::uint32_t cell, std::uint32_t offsetBits, std::uint32_t* out,
                                    std::uint8_t* offsets) const noexcept {
    const std::int32_t cx = cellX_[cell];
    const std::int32_t cy = cellY_[cell];
    const std::int32_t cz = cellZ_[cell];
    std::uint32_t n = 0;
    if (inCoordinateRange(cx - 1) && inCoordinateRange(cx + 1) && inCoordinateRange(cy - 1) &&
        inCoordinateRange(cy + 1) && inCoordinateRange(cz - 1) && inCoordinateRange(cz + 1)) {
        // Every neighbour is in range: its key is this cell's plus a constant offset (the 21-bit
        // fields neither carry nor borrow), and findCell's checks can be left out.
        const std::uint64_t key = packKey(cx, cy, cz);
        const std::uint32_t* slotCell = slotCell_.data();
        const std::uint64_t* slotKey = slotKey_.data();
        const unsigned shift = 64u - tableBits_;
        const std::size_t mask = (std::size_t{1} << tableBits_) - 1;
        const auto probe = [&](std::size_t b) noexcept {
            const std::uint64_t k = key + kBlockKeyOffsets[b];
            for (std::size_t s = static_cast<std::size_t>((k * kSlotHash) >> shift);; s = (s + 1) & mask) {
                const std::uint32_t c = slotCell[s];
                if (c == kNone) return;
                if (slotKey[s] == k) {
                    if (offsets != nullptr) offsets[n] = static_cast<std::uint8_t>(b);
                    out[n++] = c;
                    return;
                }
            }
        };
        if (offsetBits == kAllOffsets) {
            for (std::size_t b = 0; b < kBlockKeyOffsets.size(); ++b) probe(b);
        } else {
            for (std::uint32_t left = offsetBits; left != 0; left &= left - 1) {
                probe(static_cast<std::size_t>(std::countr_zero(left)));
            }
        }
        return n;
    }
    for (std::uint32_t left = offsetBits; left != 0; left &= left - 1) {
        const auto b = static_cast<std::size_t>(std::countr_zero(left));
        const auto dx = static_cast<std::int32_t>(b % 3) - 1;
        const auto dy = static_cast<std::int32_t>(b / 3 % 3) - 1;
        const auto dz = static_cast<std::int32_t>(b / 9) - 1;
        const std::uint32_t c = findCell(cx + dx, cy + dy, cz + dz);
        if (c == kNone) continue;
        if (offsets != nullptr) offsets[n] = static_cast<std::uint8_t>(b);
        out[n++] = c;
    }
    return n;
}

Status GridIndex::firstBadPoint(const float* x, const float* y, const float* z, std::size_t count,
                                float cellSize_mm) const noexcept {
    for (std::size_t i = 0; i < count; ++i) {
        if (!(std::isfinite(x[i]) && std::isfinite(y[i]) && std::isfinite(z[i]))) {
            return PICKLINE_FAIL(ErrorCode::kInvalidArgument, "grid index: point %zu is not finite", i);
        }
        if (!inCoordinateRange(cellCoordinate(x[i])) || !inCoordinateRange(cellCoordinate(y[i])) ||
            !inCoordinateRange(cellCoordinate(z[i]))) {
            return PICKLINE_FAIL(ErrorCode::kOutOfRange,
                                 "grid index: point %zu (%g, %g, %g) mm too far out for %g mm cells",
                                 i, static_cast<double>(x[i]), static_cast<double>(y[i]),
                                 static_cast<double>(z[i]), static_cast<double>(cellSize_mm));
        }
    }
    return {};
}

std::uint32_t GridIndex::findOrInsertCell(std::uint64_t key) noexcept {
    const std::size_t mask = (std::size_t{1} << tableBits_) - 1;
    for (std::size_t s = slotOf(key);; s = (s + 1) & mask) {
        const std::uint32_t cell = slotCell_[s];
        if (cell == kNone) {
            const auto created = static_cast<std::uint32_t>(cellCount_++);
            slotCell_[s] = created;
            slotKey_[s] = key;
            cellStart_[created + 1] = 0;
            cellSides_[created] = 0;
            return created;
        }
        if (slotKey_[s] == key) return cell;
    }
}

Status GridIndex::build(const float* x, const float* y, const float* z, std::size_t count,
                        float cellSize_mm) noexcept {
    if (count > maxPoints_) {
        return PICKLINE_FAIL(ErrorCode::kCapacity, "grid index: %zu points, capacity %zu", count,
                             maxPoints_);
    }
    if (!(cellSize_mm >= kMinCellSize_mm) || !std::isfinite(cellSize_mm)) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange, "grid index: cell size %g mm below %g mm",
                             static_cast<double>(cellSize_mm), static_cast<double>(kMinCellSize_mm));
    }
    x_ = x;
    y_ = y;
    z_ = z;
    count_ = 0;
    cellCount_ = 0;
    cellSize_mm_ = cellSize_mm;
    binSize_mm_ = static_cast<double>(cellSize_mm) * kBinMargin;
    invBinSize_ = 1.0 / binSize_mm_;
    // Table sized for this cloud (at least twice its cells), so small clouds clear little.
    tableBits_ = 1;
    while ((std::size_t{1} << tableBits_) < 2 * count && (std::size_t{1} << tableBits_) < slotCell_.size()) {
        ++tableBits_;
    }
    const std::size_t slots = std::size_t{1} << tableBits_;
    for (std::size_t s = 0; s < slots; ++s) slotCell_[s] = kNone;
    cellStart_[0] = 0;
    // Cell coordinates and cell halves of every point in a loop the compiler runs two doubles a
    // lane, with cellCoordinate's and fractionInCell's arithmetic; points that are not finite or
    // out of range are only flagged here and reported by firstBadPoint.
    std::int32_t* px = pointX_.data();
    std::int32_t* py = pointY_.data();
    std::int32_t* pz = pointZ_.data();
    std::uint8_t* side = pointSide_.data();
    constexpr double kLimit = kMaxCellCoordinate;
    const double inv = invBinSize_;
    std::uint32_t bad = 0;
    for (std::size_t i = 0; i < count; ++i) {
        const double tx = static_cast<double>(x[i]) * inv;
        const double ty = static_cast<double>(y[i]) * inv;
        const double tz = static_cast<double>(z[i]) * inv;
        const double fx = std::floor(tx);
        const double fy = std::floor(ty);
        const double fz = std::floor(tz);
        const bool okX = (fx >= -kLimit) & (fx <= kLimit);  // false for NaN and infinities
        const bool okY = (fy >= -kLimit) & (fy <= kLimit);
        const bool okZ = (fz >= -kLimit) & (fz <= kLimit);
        bad |= static_cast<std::uint32_t>(!(okX & okY & okZ));
        px[i] = static_cast<std::int32_t>(okX ? fx : 0.0);
        py[i] = static_cast<std::int32_t>(okY ? fy : 0.0);
        pz[i] = static_cast<std::int32_t>(okZ ? fz : 0.0);
        side[i] = static_cast<std::uint8_t>((tx - fx >= 0.5 ? 1u : 0u) | (ty - fy >= 0.5 ? 2u : 0u) |
                                            (tz - fz >= 0.5 ? 4u : 0u));
    }
    if (bad != 0) return firstBadPoint(x, y, z, count, cellSize_mm);
    // Consecutive points often share a cell (a scan of a twig or a surface): the previous key
    // answers those without the table, and the run's length is added to the cell's count once.
    std::uint32_t* pointCell = pointCell_.data();
    std::uint32_t* cellStart = cellStart_.data();
    // The previous point's cell coordinates, none at first (coordinates are within +-2^20).
    std::int32_t lastX = std::numeric_limits<std::int32_t>::min();
    std::int32_t lastY = 0;
    std::int32_t lastZ = 0;
    std::uint32_t lastCell = kNone;
    std::uint32_t run = 0;
    for (std::size_t i = 0; i < count; ++i) {
        if (px[i] != lastX || py[i] != lastY || pz[i] != lastZ) {
            if (run != 0) cellStart[lastCell + 1] += run;
            run = 0;
            lastX = px[i];
            lastY = py[i];
            lastZ = pz[i];
            const std::size_t before = cellCount_;
            lastCell = findOrInsertCell(packKey(lastX, lastY, lastZ));
            if (cellCount_ != before) {
                cellX_[lastCell] = px[i];
                cellY_[lastCell] = py[i];
                cellZ_[lastCell] = pz[i];
            }
        }
        pointCell[i] = lastCell;
        ++run;
    }
    if (run != 0) cellStart[lastCell + 1] += run;
    std::uint32_t* fill = cellFill_.data();
    for (std::size_t c = 0; c < cellCount_; ++c) {
        cellStart[c + 1] += cellStart[c];
        fill[c] = cellStart[c];
    }
    // Plain pointers: the stores cannot alias the members then, which stay in registers.
    float* sx = sx_.data();
    float* sy = sy_.data();
    float* sz = sz_.data();
    std::uint32_t* sortedIndex = sortedIndex_.data();
    std::uint32_t* sortedCell = sortedCell_.data();
    std::uint32_t* pointSlot = pointSlot_.data();
    std::uint8_t* sortedSide = sortedSide_.data();
    std::uint8_t* cellSides = cellSides_.data();
    for (std::size_t i = 0; i < count; ++i) {
        const std::uint32_t c = pointCell[i];
        const std::uint32_t s = fill[c]++;
        sx[s] = x[i];
        sy[s] = y[i];
        sz[s] = z[i];
        sortedIndex[s] = static_cast<std::uint32_t>(i);
        sortedCell[s] = c;
        pointSlot[i] = s;
        sortedSide[s] = side[i];
        cellSides[c] = static_cast<std::uint8_t>(cellSides[c] | (1u << side[i]));
    }
    for (int a = 0; a < 3; ++a) {
        minCell_[a] = 0;
        maxCell_[a] = 0;
    }
    if (cellCount_ > 0) {
        // One axis a loop: plain min/max reductions, which the compiler runs four lanes wide.
        const std::int32_t* axes[3] = {cellX_.data(), cellY_.data(), cellZ_.data()};
        for (int a = 0; a < 3; ++a) {
            const std::int32_t* v = axes[a];
            std::int32_t lo = v[0];
            std::int32_t hi = v[0];
            for (std::size_t c = 1; c < cellCount_; ++c) {
                lo = std::min(lo, v[c]);
                hi = std::max(hi, v[c]);
            }
            minCell_[a] = lo;
            maxCell_[a] = hi;
        }
    }
    count_ = count;
    return {};
}

void GridIndex::visitCell(std::uint32_t cell, std::uint32_t i, TopK& top) const noexcept {
    const float qx = x_[i];
    const float qy = y_[i];
    const float qz = z_[i];
    for (std::uint32_t s = cellStart_[cell]; s < cellStart_[cell + 1]; ++s) {
        const std::uint32_t j = sortedIndex_[s];
        if (j == i) continue;
        top.offer(squaredDistance(qx, qy, qz, sx_[s], sy_[s], sz_[s]), j);
    }
}

void GridIndex::visitShell(std::int32_t cx, std::int32_t cy, std::int32_t cz, std::int32_t s,
                           std::uint32_t i, TopK& top) const noexcept {
    if (s == 0) {
        const std::uint32_t cell = findCell(cx, cy, cz);
        if (cell != kNone) visitCell(cell, i, top);
        return;
    }
    const std::int64_t side = 2 * static_cast<std::int64_t>(s) + 1;
    const std::int64_t inner = side - 2;
    const std::int64_t shellCells = side * side * side - inner * inner * inner;
    if (shellCells > static_cast<std::int64_t>(cellCount_)) {
        // Fewer occupied cells than shell cells: scan the occupied ones (in creation order).
        for (std::size_t c = 0; c < cellCount_; ++c) {
            const std::int32_t d = maxInt(maxInt(absInt(cellX_[c] - cx), absInt(cellY_[c] - cy)),
                                          absInt(cellZ_[c] - cz));
            if (d == s) visitCell(static_cast<std::uint32_t>(c), i, top);
        }
        return;
    }
    for (std::int32_t dz = -s; dz <= s; ++dz) {
        for (std::int32_t dy = -s; dy <= s; ++dy) {
            const bool face = dz == -s || dz == s || dy == -s || dy == s;
            const std::int32_t step = face ? 1 : 2 * s;
            for (std::int32_t dx = -s; dx <= s; dx += step) {
                const std::uint32_t cell = findCell(cx + dx, cy + dy, cz + dz);
                if (cell != kNone) visitCell(cell, i, top);
            }
        }
    }
}

bool GridIndex::blockCoversAll(std::int32_t cx, std::int32_t cy, std::int32_t cz,
                               std::int32_t s) const noexcept {
    const std::int32_t c[3] = {cx, cy, cz};
    for (int a = 0; a < 3; ++a) {
        if (c[a] - s > minCell_[a] || c[a] + s < maxCell_[a]) return false;
    }
    return true;
}

std::size_t GridIndex::nearest(std::uint32_t i, std::size_t k, float* d2,
                               std::uint32_t* index) const noexcept {
    if (k == 0 || i >= count_) return 0;
    TopK top{d2, index, k, 0};
    const float q[3] = {x_[i], y_[i], z_[i]};
    const std::int32_t c[3] = {cellCoordinate(q[0]), cellCoordinate(q[1]), cellCoordinate(q[2])};
    for (std::int32_t s = 0;; ++s) {
        visitShell(c[0], c[1], c[2], s, i, top);
        if (blockCoversAll(c[0], c[1], c[2], s)) break;
        if (top.found < k) continue;
        // Unseen points lie in cells at Chebyshev distance > s, so at least `gap` away on an axis.
        double gap = 0.0;
        for (int a = 0; a < 3; ++a) {
            const double lo = static_cast<double>(c[a] - s) * binSize_mm_;
            const double hi = static_cast<double>(c[a] + s + 1) * binSize_mm_;
            const double v = static_cast<double>(q[a]);
            const double g = (v - lo < hi - v) ? v - lo : hi - v;
            if (a == 0 || g < gap) gap = g;
        }
        if (gap < 0.0) gap = 0.0;
        if (static_cast<double>(top.d2[k - 1]) < gap * gap * kCertifyMargin) break;
    }
    return top.found;
}

}  // namespace pickline::clustering
