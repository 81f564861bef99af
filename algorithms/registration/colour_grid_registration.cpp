#include "algorithms/registration/colour_grid_registration.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace pickline::registration {

Status ColourGridRegistration::configure(const ColourGridParams& params, const CameraModel& depth,
                                         const CameraModel& colour,
                                         const RigidTransform& colourFromDepth,
                                         Arena& arena) noexcept {
    PICKLINE_TRY(depth.validate("colour grid: depth camera"));
    PICKLINE_TRY(colour.validate("colour grid: colour camera"));
    PICKLINE_TRY(colourFromDepth.validate("colour grid: colourFromDepth"));
    if (params.scale < 1 || params.scale > 8) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange, "colour grid: scale %d must be 1..8",
                             params.scale);
    }
    if (params.maxLookupRadius < 0 || params.maxLookupRadius > 16) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange,
                             "colour grid: maxLookupRadius %d must be 0..16",
                             params.maxLookupRadius);
    }
    params_ = params;
    const Intrinsics& c = colour.intrinsics;
    colourWidth_ = c.width;
    colourHeight_ = c.height;
    depthWidth_ = depth.intrinsics.width;
    depthHeight_ = depth.intrinsics.height;
    gridWidth_ = (colourWidth_ + params.scale - 1) / params.scale;
    gridHeight_ = (colourHeight_ + params.scale - 1) / params.scale;
    projection_.configure(c);
    for (int i = 0; i < 9; ++i) r_[i] = static_cast<float>(colourFromDepth.rotation(i / 3, i % 3));
    for (int i = 0; i < 3; ++i) t_[i] = static_cast<float>(colourFromDepth.translation_mm(i));
    gridFx_ = projection_.fx() / static_cast<float>(params.scale);

    const std::size_t cells =
        static_cast<std::size_t>(gridWidth_) * static_cast<std::size_t>(gridHeight_);
    auto labels = arena.allocate<std::uint8_t>(cells, "colour_grid.labels");
    if (!labels) return std::unexpected(labels.error());
    labels_ = LabelView::packed(labels->data(), gridWidth_, gridHeight_);
    auto sample = arena.allocate<std::uint32_t>(cells, "colour_grid.cell_sample");
    if (!sample) return std::unexpected(sample.error());
    cellSample_ = *sample;
    auto z = arena.allocate<float>(cells, "colour_grid.cell_z");
    if (!z) return std::unexpected(z.error());
    cellZ_ = *z;

    // Colour pixel index -> grid cell: row = index / width as (index * m) >> 40 with
    // m = floor(2^40 / width) + 1, exact for index < 2^24 and width <= 2^16 (the error
    // index * (m - 2^40 / width) / 2^40 < 2^-16 stays below the 1 / width that the fraction of
    // index / width is short of the next integer), then per-row and per-column tables.
    if (static_cast<std::uint64_t>(colourWidth_) * static_cast<std::uint64_t>(colourHeight_) >= (1ull << 24) ||
        colourWidth_ > (1 << 16)) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange,
                             "colour grid: colour image %dx%d beyond 2^24 pixels or 65536 columns",
                             colourWidth_, colourHeight_);
    }
    rowDivisor_ = (std::uint64_t{1} << kDivisorShift) / static_cast<std::uint32_t>(colourWidth_) + 1;
    auto rowCell = arena.allocate<std::uint32_t>(static_cast<std::size_t>(colourHeight_), "colour_grid.row_cell");
    if (!rowCell) return std::unexpected(rowCell.error());
    rowCell_ = *rowCell;
    auto columnCell = arena.allocate<std::uint32_t>(static_cast<std::size_t>(colourWidth_), "colour_grid.column_cell");
    if (!columnCell) return std::unexpected(columnCell.error());
    columnCell_ = *columnCell;

    const int r = params.maxLookupRadius;
    const auto side = static_cast<std::size_t>(2 * r + 1);
    auto offsets = arena.allocate<Offset>(side * side, "colour_grid.offsets");
    if (!offsets) return std::unexpected(offsets.error());
    offsets_ = *offsets;
    auto within = arena.allocate<std::uint32_t>(static_cast<std::size_t>(r + 1),
                                                "colour_grid.offsets_within");
    if (!within) return std::unexpected(within.error());
    offsetsWithin_ = *within;
    auto steps = arena.allocate<std::int32_t>(side * side, "colour_grid.offset_cells");
    if (!steps) return std::unexpected(steps.error());
    offsetCells_ = *steps;
    if (arena.isSizing()) return {};
    for (int v = 0; v < colourHeight_; ++v) {
        rowCell_[static_cast<std::size_t>(v)] = static_cast<std::uint32_t>((v / params.scale) * gridWidth_);
    }
    for (int u = 0; u < colourWidth_; ++u) {
        columnCell_[static_cast<std::size_t>(u)] = static_cast<std::uint32_t>(u / params.scale);
    }
    std::size_t n = 0;
    for (int dy = -r; dy <= r; ++dy) {
        for (int dx = -r; dx <= r; ++dx) {
            offsets_[n++] = {static_cast<std::int16_t>(dx), static_cast<std::int16_t>(dy),
                             dx * dx + dy * dy};
        }
    }
    // Stable: equal distances keep row-then-column order.
    std::stable_sort(offsets_.begin(), offsets_.end(),
                     [](const Offset& a, const Offset& b) { return a.r2 < b.r2; });
    for (std::size_t i = 0; i < offsets_.size(); ++i) {
        offsetCells_[i] = offsets_[i].dy * gridWidth_ + offsets_[i].dx;
    }
    for (int radius = 0; radius <= r; ++radius) {
        std::uint32_t count = 0;
        while (count < offsets_.size() && offsets_[count].r2 <= radius * radius) ++count;
        offsetsWithin_[static_cast<std::size_t>(radius)] = count;
    }
    return {};
}

void ColourGridRegistration::reduceLabels(ConstLabelView colourLabels) noexcept {
    const int s = params_.scale;
    const std::uint8_t first = params_.priorityLabel;
    const std::uint8_t second = params_.secondLabel;
    for (int gy = 0; gy < gridHeight_; ++gy) {
        std::uint8_t* out = labels_.row(gy);
        const int y0 = gy * s;
        const int y1 = std::min(colourHeight_, y0 + s);
        for (int gx = 0; gx < gridWidth_; ++gx) {
            const int x0 = gx * s;
            const int x1 = std::min(colourWidth_, x0 + s);
            bool hasFirst = false;
            bool hasSecond = false;
            for (int y = y0; y < y1; ++y) {
                const std::uint8_t* in = colourLabels.row(y);
                for (int x = x0; x < x1; ++x) {
                    hasFirst = hasFirst || in[x] == first;
                    hasSecond = hasSecond || in[x] == second;
                }
            }
            out[gx] = hasFirst ? first : (hasSecond ? second : std::uint8_t{kLabelBackground});
        }
    }
}

// Scale 2: each cell is two pixels of two rows. The flags are bytes 0 / 1 combined with | and
// the label chosen arithmetically, so the loop has no branch and the compiler vectorises it.
void ColourGridRegistration::reduceLabelsBy2(ConstLabelView colourLabels) noexcept {
    const std::uint8_t first = params_.priorityLabel;
    const std::uint8_t second = params_.secondLabel;
    const int fullCells = colourWidth_ / 2;  // cells with both columns inside the image
    for (int gy = 0; gy < gridHeight_; ++gy) {
        std::uint8_t* out = labels_.row(gy);
        const std::uint8_t* r0 = colourLabels.row(2 * gy);
        const std::uint8_t* r1 = 2 * gy + 1 < colourHeight_ ? colourLabels.row(2 * gy + 1) : r0;
        for (int gx = 0; gx < fullCells; ++gx) {
            const std::uint8_t a = r0[2 * gx], b = r0[2 * gx + 1], c = r1[2 * gx], d = r1[2 * gx + 1];
            const auto f = static_cast<std::uint8_t>((a == first) | (b == first) | (c == first) | (d == first));
            const auto g = static_cast<std::uint8_t>((a == second) | (b == second) | (c == second) | (d == second));
            // f ? first : (g ? second : 0), as masks: 0 - 1 = 0xFF.
            const auto fm = static_cast<std::uint8_t>(0u - f);
            const auto gm = static_cast<std::uint8_t>(0u - g);
            out[gx] = static_cast<std::uint8_t>((fm & first) | (~fm & gm & second));
        }
        if (fullCells < gridWidth_) {  // odd width: the last cell has one column
            const int x = 2 * fullCells;
            const std::uint8_t a = r0[x], c = r1[x];
            out[fullCells] = a == first || c == first ? first
                             : (a == second || c == second ? second : std::uint8_t{kLabelBackground});
        }
    }
}

void ColourGridRegistration::splat(const XyzPlanes& xyz, ColourGridStats& stats) noexcept {
    const float s = static_cast<float>(params_.scale);
    for (int v = 0; v < depthHeight_; ++v) {
        const float* xr = xyz.x_mm.row(v);
        const float* yr = xyz.y_mm.row(v);
        const float* zr = xyz.z_mm.row(v);
        for (int u = 0; u < depthWidth_; ++u) {
            if (!hasDepth(zr[u])) continue;
            const float px = xr[u], py = yr[u], pz = zr[u];
            const float cx = r_[0] * px + r_[1] * py + r_[2] * pz + t_[0];
            const float cy = r_[3] * px + r_[4] * py + r_[5] * pz + t_[1];
            const float cz = r_[6] * px + r_[7] * py + r_[8] * pz + t_[2];
            // Colour pixel centres are integers; cell j holds pixels j*s .. j*s+s-1.
            float uc = 0.0f, vc = 0.0f;
            if (!projection_.nearestPixel(cx, cy, cz, uc, vc)) {
                ++stats.outside;
                continue;
            }
            const int gx = static_cast<int>(std::floor(uc / s));
            const int gy = static_cast<int>(std::floor(vc / s));
            const auto cell = static_cast<std::size_t>(gy) * static_cast<std::size_t>(gridWidth_) +
                              static_cast<std::size_t>(gx);
            const auto index = static_cast<std::uint32_t>(v * depthWidth_ + u);
            ++stats.samples;
            if (cellSample_[cell] == kNoSample || cz < cellZ_[cell]) {
                if (cellSample_[cell] == kNoSample) ++stats.occupiedCells;
                cellSample_[cell] = index;
                cellZ_[cell] = cz;
            }
        }
    }
}

void ColourGridRegistration::reduce(ConstLabelView colourLabels) noexcept {
    if (params_.scale == 2 && params_.fastReduction) {
        reduceLabelsBy2(colourLabels);
    } else {
        reduceLabels(colourLabels);
    }
}

Expected<ColourGridStats> ColourGridRegistration::process(ConstLabelView colourLabels,
                                                          const XyzPlanes& xyz) noexcept {
    PICKLINE_TRY(checkSize(colourLabels, colourWidth_, colourHeight_, "colour label map"));
    PICKLINE_TRY(checkSize(xyz.z_mm, depthWidth_, depthHeight_, "colour grid: XYZ planes"));
    reduce(colourLabels);
    std::fill(cellSample_.begin(), cellSample_.end(), kNoSample);
    ColourGridStats stats;
    splat(xyz, stats);
    return stats;
}

// The XYZ planes at the depth size, and a projection (colour pixel and depth) for every depth pixel.
Status ColourGridRegistration::checkProjected(const XyzPlanes& xyz, std::span<const std::uint32_t> colourPixels,
                                              std::span<const float> colourZ) const noexcept {
    PICKLINE_TRY(checkSize(xyz.z_mm, depthWidth_, depthHeight_, "colour grid: XYZ planes"));
    const auto depthPixels = static_cast<std::size_t>(depthWidth_) * static_cast<std::size_t>(depthHeight_);
    if (colourPixels.size() < depthPixels || colourZ.size() < depthPixels) {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument,
                             "colour grid: %zu projections for %zu depth pixels", colourPixels.size(),
                             depthPixels);
    }
    return {};
}

Expected<ColourGridStats> ColourGridRegistration::process(ConstLabelView colourLabels,
                                                          const XyzPlanes& xyz,
                                                          std::span<const std::uint32_t> colourPixels,
                                                          std::span<const float> colourZ) noexcept {
    PICKLINE_TRY(checkSize(colourLabels, colourWidth_, colourHeight_, "colour label map"));
    PICKLINE_TRY(checkProjected(xyz, colourPixels, colourZ));
    reduce(colourLabels);
    ColourGridStats stats;
    splatProjected(xyz, colourPixels, colourZ, stats);
    return stats;
}

Expected<ColourGridStats> ColourGridRegistration::processDepth(const XyzPlanes& xyz,
                                                               std::span<const std::uint32_t> colourPixels,
                                                               std::span<const float> colourZ) noexcept {
    PICKLINE_TRY(checkProjected(xyz, colourPixels, colourZ));
    for (int y = 0; y < gridHeight_; ++y) {
        std::memset(labels_.row(y), kLabelBackground, static_cast<std::size_t>(gridWidth_));
    }
    ColourGridStats stats;
    splatProjected(xyz, colourPixels, colourZ, stats);
    return stats;
}

void ColourGridRegistration::splatProjected(const XyzPlanes& xyz,
                                            std::span<const std::uint32_t> colourPixels,
                                            std::span<const float> colourZ,
                                            ColourGridStats& stats) noexcept {
    const auto cw = static_cast<std::uint32_t>(colourWidth_);
    const float* zs = xyz.z_mm.data();
    const std::uint32_t* rowCell = rowCell_.data();
    const std::uint32_t* columnCell = columnCell_.data();
    const std::size_t n = static_cast<std::size_t>(depthWidth_) * static_cast<std::size_t>(depthHeight_);
    const auto gw = static_cast<std::size_t>(gridWidth_);
    std::uint32_t* sample = cellSample_.data();
    float* sampleZ = cellZ_.data();
    // The last frame's samples are cleared a grid row at a time just before a sample first lands
    // at or below that row (depth rows land on colour rows in about their order), so each row is
    // cleared while it is about to be used instead of in a pass of its own: cells [0, cleared)
    // hold no sample of an earlier frame.
    std::size_t cleared = 0;
    for (std::size_t i = 0; i < n; ++i) {
        if (!hasDepth(zs[i])) continue;
        const std::uint32_t pixel = colourPixels[i];
        if (pixel == 0xFFFFFFFFu) {
            ++stats.outside;
            continue;
        }
        // pixel / cw by a multiply and shift (exact: see configure()), then the cell of that
        // row and column from the tables.
        const auto row = static_cast<std::uint32_t>((static_cast<std::uint64_t>(pixel) * rowDivisor_) >> kDivisorShift);
        const std::size_t rowEnd = static_cast<std::size_t>(rowCell[row]) + gw;
        if (rowEnd > cleared) {
            std::fill(sample + cleared, sample + rowEnd, kNoSample);
            cleared = rowEnd;
        }
        const std::size_t cell = static_cast<std::size_t>(rowCell[row]) + columnCell[pixel - row * cw];
        const float cz = colourZ[i];
        ++stats.samples;
        if (sample[cell] == kNoSample || cz < sampleZ[cell]) {
            if (sample[cell] == kNoSample) ++stats.occupiedCells;
            sample[cell] = static_cast<std::uint32_t>(i);
            sampleZ[cell] = cz;
        }
    }
    std::fill(sample + cleared, sample + gw * static_cast<std::size_t>(gridHeight_), kNoSample);
}

std::uint32_t ColourGridRegistration::lookup(int x, int y, int radius,
                                             int requireLabel) const noexcept {
    const std::uint32_t cell = lookupCell(x, y, radius, requireLabel);
    return cell == kNoSample ? kNoSample : cellSample_[cell];
}

std::uint32_t ColourGridRegistration::lookupCell(int x, int y, int radius,
                                                 int requireLabel) const noexcept {
    const int r = std::clamp(radius, 0, params_.maxLookupRadius);
    const std::uint32_t count = offsetsWithin_[static_cast<std::size_t>(r)];
    if (x >= r && y >= r && x < gridWidth_ - r && y < gridHeight_ - r) {
        // The whole window inside the grid: the same offsets in the same order as cell steps.
        const std::size_t base = static_cast<std::size_t>(y) * static_cast<std::size_t>(gridWidth_) +
                                 static_cast<std::size_t>(x);
        const std::uint32_t* sample = cellSample_.data();
        const std::uint8_t* label = labels_.data();
        for (std::uint32_t i = 0; i < count; ++i) {
            const std::size_t cell = base + static_cast<std::size_t>(static_cast<std::ptrdiff_t>(offsetCells_[i]));
            if (sample[cell] == kNoSample) continue;
            if (requireLabel >= 0 && label[cell] != requireLabel) continue;
            return static_cast<std::uint32_t>(cell);
        }
        return kNoSample;
    }
    for (std::uint32_t i = 0; i < count; ++i) {
        const int cx = x + offsets_[i].dx;
        const int cy = y + offsets_[i].dy;
        if (cx < 0 || cy < 0 || cx >= gridWidth_ || cy >= gridHeight_) continue;
        const auto cell = static_cast<std::size_t>(cy) * static_cast<std::size_t>(gridWidth_) +
                          static_cast<std::size_t>(cx);
        if (cellSample_[cell] == kNoSample) continue;
        if (requireLabel >= 0 && labels_.at(cx, cy) != requireLabel) continue;
        return static_cast<std::uint32_t>(cell);
    }
    return kNoSample;
}

}  // namespace pickline::registration
