#include "algorithms/morphology/thick_branch_removal.hpp"

#include <algorithm>
#include <cmath>

namespace pickline::morphology {

namespace {

constexpr std::uint16_t kStraight = 3;  // chamfer 3-4: thirds of a pixel
constexpr std::uint16_t kDiagonal = 4;
constexpr std::uint16_t kFar = 0xFFFF;

inline std::uint16_t minPlus(std::uint16_t a, std::uint16_t b, std::uint16_t w) noexcept {
    const std::uint32_t bw = static_cast<std::uint32_t>(b) + w;
    return static_cast<std::uint16_t>(std::min<std::uint32_t>(a, bw));
}

inline std::uint16_t maxMinus(std::uint16_t a, std::uint16_t b, std::uint16_t w) noexcept {
    return b > w && b - w > a ? static_cast<std::uint16_t>(b - w) : a;
}

}  // namespace

Status ThickBranchRemoval::configure(const ThickBranchParams& params, float focal_px,
                                     int maxWidth, int maxHeight, Arena& arena) noexcept {
    if (!(params.coreHalfWidth_mm > 0.0f) || !(params.fallbackDepth_mm > 0.0f) ||
        !(params.farDepth_mm >= params.fallbackDepth_mm)) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange,
                             "thick branches: coreHalfWidth_mm %g and fallbackDepth_mm %g must be "
                             "positive, farDepth_mm %g at least the fallback",
                             static_cast<double>(params.coreHalfWidth_mm),
                             static_cast<double>(params.fallbackDepth_mm),
                             static_cast<double>(params.farDepth_mm));
    }
    if (params.marginPx < 0 || params.marginPx > 64) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange, "thick branches: marginPx %d must be 0..64",
                             params.marginPx);
    }
    if (!(focal_px > 0.0f) || maxWidth <= 0 || maxHeight <= 0 || maxWidth > 8192 ||
        maxHeight > 8192) {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument,
                             "thick branches: focal %g px and size %dx%d must be positive (<= 8192)",
                             static_cast<double>(focal_px), maxWidth, maxHeight);
    }
    params_ = params;
    focal_px_ = focal_px;
    maxWidth_ = maxWidth;
    maxHeight_ = maxHeight;
    const auto padded = static_cast<std::size_t>(maxWidth + 2) * static_cast<std::size_t>(maxHeight + 2);
    auto dist = arena.allocate<std::uint16_t>(padded, "thick_branches.distance");
    if (!dist) return std::unexpected(dist.error());
    dist_ = *dist;
    auto reach = arena.allocate<std::uint16_t>(padded, "thick_branches.reach");
    if (!reach) return std::unexpected(reach.error());
    reach_ = *reach;
    return {};
}

void ThickBranchRemoval::load(ConstLabelView labels) noexcept {
    std::fill(dist_.begin(), dist_.begin() + static_cast<std::ptrdiff_t>(stride_ * (height_ + 2)),
              std::uint16_t{0});
    std::fill(reach_.begin(), reach_.begin() + static_cast<std::ptrdiff_t>(stride_ * (height_ + 2)),
              std::uint16_t{0});
    for (int y = 0; y < height_; ++y) {
        const std::uint8_t* in = labels.row(y);
        std::uint16_t* d = dist_.data() + index(0, y);
        for (int x = 0; x < width_; ++x) d[x] = in[x] == params_.twigLabel ? kFar : 0;
    }
}

void ThickBranchRemoval::distanceTransform() noexcept {
    const auto s = static_cast<std::ptrdiff_t>(stride_);
    for (int y = 0; y < height_; ++y) {
        std::uint16_t* d = dist_.data() + index(0, y);
        for (int x = 0; x < width_; ++x) {
            if (d[x] == 0) continue;
            std::uint16_t v = d[x];
            v = minPlus(v, d[x - 1], kStraight);
            v = minPlus(v, d[x - s], kStraight);
            v = minPlus(v, d[x - s - 1], kDiagonal);
            v = minPlus(v, d[x - s + 1], kDiagonal);
            d[x] = v;
        }
    }
    for (int y = height_ - 1; y >= 0; --y) {
        std::uint16_t* d = dist_.data() + index(0, y);
        for (int x = width_ - 1; x >= 0; --x) {
            if (d[x] == 0) continue;
            std::uint16_t v = d[x];
            v = minPlus(v, d[x + 1], kStraight);
            v = minPlus(v, d[x + s], kStraight);
            v = minPlus(v, d[x + s + 1], kDiagonal);
            v = minPlus(v, d[x + s - 1], kDiagonal);
            d[x] = v;
        }
    }
}

// Forward pass row y: first the previous row's three terms for every twig pixel (no dependency
// along the row), then the left neighbour's term in a scan; backward passes mirror it.
void ThickBranchRemoval::distanceTransformSplit() noexcept {
    const auto s = static_cast<std::ptrdiff_t>(stride_);
    const int w = width_;
    for (int y = 0; y < height_; ++y) {
        std::uint16_t* d = dist_.data() + index(0, y);
        const std::uint16_t* up = d - s;
        for (int x = 0; x < w; ++x) {
            const std::uint32_t a = std::min<std::uint32_t>(up[x] + kStraight,
                                                            std::min<std::uint32_t>(up[x - 1], up[x + 1]) + kDiagonal);
            const std::uint16_t v = static_cast<std::uint16_t>(std::min<std::uint32_t>(d[x], a));
            d[x] = d[x] == 0 ? std::uint16_t{0} : v;
        }
        for (int x = 0; x < w; ++x) {
            if (d[x] == 0) continue;
            d[x] = minPlus(d[x], d[x - 1], kStraight);
        }
    }
    for (int y = height_ - 1; y >= 0; --y) {
        std::uint16_t* d = dist_.data() + index(0, y);
        const std::uint16_t* down = d + s;
        for (int x = 0; x < w; ++x) {
            const std::uint32_t a = std::min<std::uint32_t>(down[x] + kStraight,
                                                            std::min<std::uint32_t>(down[x - 1], down[x + 1]) + kDiagonal);
            const std::uint16_t v = static_cast<std::uint16_t>(std::min<std::uint32_t>(d[x], a));
            d[x] = d[x] == 0 ? std::uint16_t{0} : v;
        }
        for (int x = w - 1; x >= 0; --x) {
            if (d[x] == 0) continue;
            d[x] = minPlus(d[x], d[x + 1], kStraight);
        }
    }
}

void ThickBranchRemoval::reconstructSplit() noexcept {
    const auto s = static_cast<std::ptrdiff_t>(stride_);
    const int w = width_;
    // Returns the row's largest value: a row whose values are all <= kStraight cannot change
    // along itself (every r[x-1] - 3 <= 0), so its scan is skipped. Most rows hold no thick branch.
    auto fromRow = [w](std::uint16_t* r, const std::uint16_t* o) {
        int top = 0;
        for (int x = 0; x < w; ++x) {
            // max(r, o[x] - 3, o[x-1] - 4, o[x+1] - 4), each term only when positive.
            const int a = std::max(static_cast<int>(o[x]) - static_cast<int>(kStraight),
                                   std::max(static_cast<int>(o[x - 1]), static_cast<int>(o[x + 1])) -
                                       static_cast<int>(kDiagonal));
            const int v = std::max(static_cast<int>(r[x]), a);
            r[x] = static_cast<std::uint16_t>(v);
            top = std::max(top, v);
        }
        return top;
    };
    for (int y = 0; y < height_; ++y) {
        std::uint16_t* r = reach_.data() + index(0, y);
        if (fromRow(r, r - s) <= static_cast<int>(kStraight)) continue;
        for (int x = 0; x < w; ++x) r[x] = maxMinus(r[x], r[x - 1], kStraight);
    }
    for (int y = height_ - 1; y >= 0; --y) {
        std::uint16_t* r = reach_.data() + index(0, y);
        if (fromRow(r, r + s) <= static_cast<int>(kStraight)) continue;
        for (int x = w - 1; x >= 0; --x) r[x] = maxMinus(r[x], r[x + 1], kStraight);
    }
}

void ThickBranchRemoval::findCores(const DepthLookup& depth) noexcept {
    // d / 3 pixels * z / focal >= half-width  <=>  d * z >= 3 * half-width * focal.
    const float need = static_cast<float>(kStraight) * params_.coreHalfWidth_mm * focal_px_;
    const float farNeed = need / params_.farDepth_mm;  // smallest d that can be a core
    const auto margin = static_cast<std::uint32_t>(params_.marginPx) * kStraight;
    for (int y = 0; y < height_; ++y) {
        const std::uint16_t* d = dist_.data() + index(0, y);
        std::uint16_t* r = reach_.data() + index(0, y);
        for (int x = 0; x < width_; ++x) {
            const float dx = static_cast<float>(d[x]);
            if (d[x] == 0 || dx < farNeed) continue;
            float z = 0.0f;
            if (depth.depthAt != nullptr) {
                z = depth.depthAt(depth.context, x, y);
                ++stats_.lookups;
            }
            if (!(z > 0.0f)) z = params_.fallbackDepth_mm;
            if (dx * z < need) continue;
            ++stats_.corePixels;
            r[x] = static_cast<std::uint16_t>(std::min<std::uint32_t>(d[x] + margin, 0xFFFEu));
        }
    }
}

void ThickBranchRemoval::reconstruct() noexcept {
    const auto s = static_cast<std::ptrdiff_t>(stride_);
    for (int y = 0; y < height_; ++y) {
        std::uint16_t* r = reach_.data() + index(0, y);
        for (int x = 0; x < width_; ++x) {
            std::uint16_t v = r[x];
            v = maxMinus(v, r[x - 1], kStraight);
            v = maxMinus(v, r[x - s], kStraight);
            v = maxMinus(v, r[x - s - 1], kDiagonal);
            v = maxMinus(v, r[x - s + 1], kDiagonal);
            r[x] = v;
        }
    }
    for (int y = height_ - 1; y >= 0; --y) {
        std::uint16_t* r = reach_.data() + index(0, y);
        for (int x = width_ - 1; x >= 0; --x) {
            std::uint16_t v = r[x];
            v = maxMinus(v, r[x + 1], kStraight);
            v = maxMinus(v, r[x + s], kStraight);
            v = maxMinus(v, r[x + s + 1], kDiagonal);
            v = maxMinus(v, r[x + s - 1], kDiagonal);
            r[x] = v;
        }
    }
}

Status ThickBranchRemoval::process(ConstLabelView labels, LabelView out,
                                   const DepthLookup& depth) noexcept {
    if (labels.width() > maxWidth_ || labels.height() > maxHeight_ || labels.empty()) {
        return PICKLINE_FAIL(ErrorCode::kCapacity,
                             "thick branches: label map %dx%d beyond the configured %dx%d",
                             labels.width(), labels.height(), maxWidth_, maxHeight_);
    }
    PICKLINE_TRY(checkSize(out, labels.width(), labels.height(), "thick branches: output"));
    width_ = labels.width();
    height_ = labels.height();
    stride_ = width_ + 2;
    stats_ = {};
    load(labels);
    if (params_.splitPasses) {
        distanceTransformSplit();
    } else {
        distanceTransform();
    }
    findCores(depth);
    if (params_.splitPasses) {
        reconstructSplit();
    } else {
        reconstruct();
    }
    for (int y = 0; y < height_; ++y) {
        const std::uint8_t* in = labels.row(y);
        std::uint8_t* o = out.row(y);
        const std::uint16_t* r = reach_.data() + index(0, y);
        for (int x = 0; x < width_; ++x) {
            const bool removed = in[x] == params_.twigLabel && r[x] > 0;
            stats_.removedPixels += removed ? 1u : 0u;
            o[x] = removed ? params_.replaceLabel : in[x];
        }
    }
    return {};
}

}  // namespace pickline::morphology
