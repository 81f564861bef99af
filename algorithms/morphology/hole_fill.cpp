#include "algorithms/morphology/hole_fill.hpp"

#include <algorithm>

namespace pickline::morphology {

Status HoleFill::configure(const HoleFillParams& params, int maxWidth, int maxHeight,
                           Arena& arena) noexcept {
    if (params.levelCount < 1 || params.levelCount > HoleFillParams::kMaxLevels) {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument, "hole-fill: levelCount %d must be 1..%d",
                             params.levelCount, HoleFillParams::kMaxLevels);
    }
    if (params.connectivity != 4 && params.connectivity != 8) {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument, "hole-fill: connectivity %d must be 4 or 8",
                             params.connectivity);
    }
    if (maxWidth <= 0 || maxHeight <= 0 || maxWidth > 16384 || maxHeight > 16384) {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument,
                             "hole-fill: largest image %dx%d must be 1..16384 on each side",
                             maxWidth, maxHeight);
    }
    std::array<std::uint8_t, 256> levelOf{};
    std::array<bool, 256> seen{};
    for (int i = 0; i < params.levelCount; ++i) {
        const std::uint8_t label = params.levelOrder[static_cast<std::size_t>(i)];
        if (seen[label]) {
            return PICKLINE_FAIL(ErrorCode::kInvalidArgument,
                                 "hole-fill: label %u appears twice in levelOrder", label);
        }
        seen[label] = true;
        levelOf[label] = static_cast<std::uint8_t>(i);
    }
    const std::size_t padded =
        static_cast<std::size_t>(maxWidth + 2) * static_cast<std::size_t>(maxHeight + 2);
    auto next = arena.allocate<std::uint32_t>(padded, "hole-fill.next");
    if (!next) return std::unexpected(next.error());
    auto level = arena.allocate<std::uint8_t>(padded, "hole-fill.level");
    if (!level) return std::unexpected(level.error());
    params_ = params;
    levelOf_ = levelOf;
    next_ = *next;
    level_ = *level;
    maxWidth_ = maxWidth;
    maxHeight_ = maxHeight;
    return {};
}

void HoleFill::load(ConstLabelView labels) noexcept {
    stride_ = width_ + 2;
    std::uint8_t* level = level_.data();
    const auto stride = static_cast<std::size_t>(stride_);
    std::fill_n(level, stride, kVisited);
    std::fill_n(level + stride * static_cast<std::size_t>(height_ + 1), stride, kVisited);
    for (int y = 0; y < height_; ++y) {
        const std::uint8_t* in = labels.row(y);
        std::uint8_t* out = level + index(0, y);
        out[-1] = kVisited;
        out[width_] = kVisited;
        for (int x = 0; x < width_; ++x) out[x] = levelOf_[in[x]];
    }
}

void HoleFill::push(std::uint32_t pixel, std::uint8_t level) noexcept {
    level_[pixel] = static_cast<std::uint8_t>(level | kVisited);
    next_[pixel] = kNone;
    if (head_[level] == kNone) {
        head_[level] = pixel;
    } else {
        next_[tail_[level]] = pixel;
    }
    tail_[level] = pixel;
}

void HoleFill::seedBorder() noexcept {
    auto seed = [&](int x, int y) {
        const std::uint32_t i = index(x, y);
        if ((level_[i] & kVisited) == 0) push(i, level_[i]);
    };
    for (int x = 0; x < width_; ++x) {
        seed(x, 0);
        seed(x, height_ - 1);
    }
    for (int y = 0; y < height_; ++y) {
        seed(0, y);
        seed(width_ - 1, y);
    }
}

void HoleFill::flood() noexcept {
    const std::ptrdiff_t s = stride_;
    // 4-neighbours first, then the diagonals for 8-connectivity.
    const std::ptrdiff_t offsets[8] = {1, -1, s, -s, s + 1, s - 1, -s + 1, -s - 1};
    const int directions = params_.connectivity;
    std::uint8_t* level = level_.data();
    // Pushes go to the popped level or above, so the current level only rises.
    for (int current = 0; current < params_.levelCount; ++current) {
        const auto floor = static_cast<std::uint8_t>(current);
        while (head_[floor] != kNone) {
            const std::uint32_t i = head_[floor];
            head_[floor] = next_[i];
            for (int d = 0; d < directions; ++d) {
                const auto n = static_cast<std::uint32_t>(static_cast<std::ptrdiff_t>(i) + offsets[d]);
                const std::uint8_t v = level[n];
                if ((v & kVisited) != 0) continue;  // reached already, or the frame
                push(n, std::max(floor, v));
            }
        }
    }
}

Status HoleFill::process(ConstLabelView labels, LabelView filled) noexcept {
    if (labels.empty()) {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument, "hole-fill: empty label map");
    }
    if (labels.width() > maxWidth_ || labels.height() > maxHeight_) {
        return PICKLINE_FAIL(ErrorCode::kCapacity,
                             "hole-fill: label map %dx%d exceeds the configured %dx%d",
                             labels.width(), labels.height(), maxWidth_, maxHeight_);
    }
    PICKLINE_TRY(checkSize(filled, labels.width(), labels.height(), "hole-fill: output"));
    width_ = labels.width();
    height_ = labels.height();
    load(labels);
    head_.fill(kNone);
    tail_.fill(kNone);
    seedBorder();
    flood();

    stats_ = {};
    for (int y = 0; y < height_; ++y) {
        const std::uint8_t* in = labels.row(y);
        std::uint8_t* out = filled.row(y);
        const std::uint8_t* level = level_.data() + index(0, y);
        for (int x = 0; x < width_; ++x) {
            const std::uint8_t label = in[x];
            const auto reached = static_cast<std::uint8_t>(level[x] & ~kVisited);
            if (reached > levelOf_[label]) {
                out[x] = params_.levelOrder[reached];
                ++stats_.pixelsFilled;
            } else {
                out[x] = label;
            }
        }
    }
    return {};
}

}  // namespace pickline::morphology
