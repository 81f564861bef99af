// Hole filling of the aligned label map: litchi paper Sec. II-B-2 ("we converted the aligned
// segmented image to grayscale and filled the image holes using [45]", Fig. 5-f/g).
//
// What the grey-image fill means here. The fill the paper cites is MATLAB's imfill on a grey
// image: morphological reconstruction by erosion from the image border, which raises every pixel to
// the lowest "wall" it must cross to reach the border:
//
//     filled(p) = min over paths from p to the border of ( max over the path of grey(q) ),
//
// and never lowers a pixel. The paper's grey image is its colour label rendering converted to grey
// (fruit red, twig green; rgb2gray gives red 76 < green 150, background 0), so on a label map the
// fill is the same reconstruction over class ranks: background < fruit < twig by default
// (levelOrder). Consequences, all as in the paper's grey fill: a background or depth hole closed in
// by twig becomes twig; one closed in by fruit, or by fruit and twig together, becomes fruit; fruit
// enclosed by twig alone becomes twig. Labels not in levelOrder rank with the lowest level
// (background by default) and keep their label unless raised. Paths are 4-connected by default (imfill's 2-D default), so an 8-connected
// wall closes a hole.
//
// Computed exactly in one pass by a priority flood from the border: a bucket queue per level, each
// a FIFO threaded through one `next` array, every pixel queued once. O(pixels), fixed memory.
#pragma once

#include <array>
#include <cstdint>
#include <span>

#include "algorithms/core/arena.hpp"
#include "algorithms/core/error.hpp"
#include "algorithms/core/image_view.hpp"
#include "algorithms/core/labels.hpp"

namespace pickline::morphology {

struct HoleFillParams {
    static constexpr int kMaxLevels = 8;
    // Classes from lowest grey to highest: the paper's grey conversion of its colour label image
    // (Sec. II-B-2, Fig. 5-g): background 0, fruit (red) 76, twig (green) 150.
    std::array<std::uint8_t, kMaxLevels> levelOrder = {kLabelBackground, kLabelFruit, kLabelTwig};
    int levelCount = 3;
    // 4 or 8: connectivity of the paths to the border (MATLAB imfill default for 2-D: 4).
    int connectivity = 4;
};

struct HoleFillStats {
    std::uint32_t pixelsFilled = 0;  // pixels whose label changed
};

class HoleFill {
public:
    Status configure(const HoleFillParams& params, int maxWidth, int maxHeight,
                     Arena& arena) noexcept;
    // labels: the aligned label map; filled: same size (may be the same memory as labels).
    Status process(ConstLabelView labels, LabelView filled) noexcept;
    const HoleFillStats& stats() const noexcept { return stats_; }

private:
    static constexpr std::uint32_t kNone = 0xFFFFFFFFu;
    static constexpr std::uint8_t kVisited = 0x80;  // flag in level_; the frame carries it from the start

    void load(ConstLabelView labels) noexcept;
    void push(std::uint32_t pixel, std::uint8_t level) noexcept;
    void seedBorder() noexcept;
    void flood() noexcept;
    std::uint32_t index(int x, int y) const noexcept {
        return static_cast<std::uint32_t>((y + 1) * stride_ + x + 1);
    }

    HoleFillParams params_;
    std::array<std::uint8_t, 256> levelOf_{};
    // Padded by one pixel: level of each pixel's class until it is reached, then its filled level,
    // with kVisited set.
    std::span<std::uint8_t> level_;
    std::span<std::uint32_t> next_;  // FIFO links of the bucket queues, padded like level_
    std::array<std::uint32_t, HoleFillParams::kMaxLevels> head_{};
    std::array<std::uint32_t, HoleFillParams::kMaxLevels> tail_{};
    int maxWidth_ = 0;
    int maxHeight_ = 0;
    int width_ = 0;
    int height_ = 0;
    int stride_ = 0;
    HoleFillStats stats_;
};

}  // namespace pickline::morphology
