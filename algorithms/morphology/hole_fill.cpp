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
    const std::size_t pixels =
        static_cast<std::size_t>(maxWidth) * static_cast<std::size_t>(maxHeight);
    auto next = arena.allocate<std::uint32_t>(pixels, "hole-fill.next");
    if (!next) return std::unexpected(next.error());
    auto level = arena.allocate<std::uint8_t>(pixels, "hole-fill.level");
    if (!level) return std::unexpected(level.error());
    params_ = params;
    levelOf_ = levelOf;
    next_ = *next;
    level_ = *level;
    maxWidth_ = maxWidth;
    maxHeight_ = maxHeight;
    return {};
}

void HoleFill::push(std::uint32_t pixel, std::uint8_t level) noexcept {
    level_[pixel] = level;
    next_[pixel] = kNone;
    if (head_[level] == kNone) {
        head_[level] = pixel;
    } else {
        next_[tail_[level]] = pixel;
    }
    tail_[level] = pixel;
}

void HoleFill::seedBorder(ConstLabelView labels) noexcept {
    const auto w = static_cast<std::uint32_t>(width_);
    auto seed = [&](int x, int y) {
        const std::uint32_t i = static_cast<std::uint32_t>(y) * w + static_cast<std::uint32_t>(x);
        if (level_[i] == kUnvisited) push(i, levelOf_[labels.at(x, y)]);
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

void HoleFill::flood(ConstLabelView labels) noexcept {
    const auto w = static_cast<std::uint32_t>(width_);
    constexpr int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
    constexpr int kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
    const int directions = params_.connectivity;
    // Pushes go to the popped level or above, so the current level only rises.
    for (int level = 0; level < params_.levelCount; ++level) {
        const auto current = static_cast<std::uint8_t>(level);
        while (head_[current] != kNone) {
            const std::uint32_t i = head_[current];
            head_[current] = next_[i];
            const int x = static_cast<int>(i % w);
            const int y = static_cast<int>(i / w);
            for (int d = 0; d < directions; ++d) {
                const int nx = x + kDx[d];
                const int ny = y + kDy[d];
                if (nx < 0 || ny < 0 || nx >= width_ || ny >= height_) continue;
                const std::uint32_t n = static_cast<std::uint32_t>(ny) * w + static_cast<std::uint32_t>(nx);
                if (level_[n] != kUnvisited) continue;
                push(n, std::max(current, levelOf_[labels.at(nx, ny)]));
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
    const std::size_t pixels = static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
    std::fill_n(level_.begin(), pixels, kUnvisited);
    head_.fill(kNone);
    tail_.fill(kNone);
    seedBorder(labels);
    flood(labels);

    stats_ = {};
    const auto w = static_cast<std::size_t>(width_);
    for (int y = 0; y < height_; ++y) {
        const std::uint8_t* in = labels.row(y);
        std::uint8_t* out = filled.row(y);
        const std::uint8_t* level = level_.data() + static_cast<std::size_t>(y) * w;
        for (int x = 0; x < width_; ++x) {
            const std::uint8_t label = in[x];
            if (level[x] > levelOf_[label]) {
                out[x] = params_.levelOrder[level[x]];
                ++stats_.pixelsFilled;
            } else {
                out[x] = label;
            }
        }
    }
    return {};
}

}  // namespace pickline::morphology
