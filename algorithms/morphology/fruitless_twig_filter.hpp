// Removal of fruitless twigs, litchi paper Sec. II-B-2 steps (1)-(3): an 8-connected twig region is
// kept when one of its pixels has a fruit pixel in its 7x7 neighbourhood, and removed otherwise.
// (The paper's blank border only keeps windows inside the image; a window here is clipped to the
// image, which is the same.)
//
// O(pixels), fixed memory: "has fruit within the window" is separable: along each row the OR of
// the window's shifts of the fruit flags (byte lanes), then a count down each column, kept per
// column while the rows stream by; the
// twig regions are labelled in the same pass by two-pass union-find connected-component labelling.
// The output is the twig mask of the kept regions, 0/1.
#pragma once

#include <cstdint>
#include <span>

#include "algorithms/core/arena.hpp"
#include "algorithms/core/error.hpp"
#include "algorithms/core/image_view.hpp"
#include "algorithms/core/labels.hpp"

namespace pickline::morphology {

struct FruitlessTwigParams {
    // Side of the square window searched for fruit; odd. Litchi paper Sec. II-B-2 step (2): 7x7.
    int windowSize = 7;
    std::uint8_t twigLabel = kLabelTwig;
    std::uint8_t fruitLabel = kLabelFruit;
};

struct FruitlessTwigStats {
    std::uint32_t regions = 0;      // 8-connected twig regions
    std::uint32_t regionsKept = 0;  // of which bear fruit
    // Bounding box of the output's twig pixels, inclusive; empty (keptX1 < keptX0) when none: the
    // later stages need look no further.
    int keptX0 = 0, keptY0 = 0, keptX1 = -1, keptY1 = -1;
};

class FruitlessTwigFilter {
public:
    Status configure(const FruitlessTwigParams& params, int maxWidth, int maxHeight,
                     Arena& arena) noexcept;
    // labels: the (hole-filled) label map; twigMask: 0/1 twig pixels of the kept regions, same size.
    // The two must not share memory.
    Status process(ConstLabelView labels, LabelView twigMask) noexcept;
    const FruitlessTwigStats& stats() const noexcept { return stats_; }

private:
    void countFruitAlongRows(ConstLabelView labels) noexcept;
    void slideColumnWindow(int y) noexcept;
    void labelRow(ConstLabelView labels, int y) noexcept;
    std::uint32_t find(std::uint32_t label) noexcept;
    std::uint32_t unite(std::uint32_t a, std::uint32_t b) noexcept;
    void resolve() noexcept;

    FruitlessTwigParams params_;
    int radius_ = 3;
    std::span<std::uint8_t> rowHasFruit_;   // fruit within the window along the row, 0/1
    std::span<std::uint8_t> rowFlags_;      // one row's fruit flags, framed by the window radius
    std::span<std::uint16_t> columnCount_;  // rows of the window with rowHasFruit_ set, per column
    std::span<std::uint32_t> labels_;       // provisional region label per pixel, 0 = not twig
    std::span<std::uint32_t> parent_;       // union-find over provisional labels
    std::span<std::uint8_t> fruitful_;      // per provisional label, then per root
    std::uint32_t labelCount_ = 0;
    int maxWidth_ = 0;
    int maxHeight_ = 0;
    int width_ = 0;
    int height_ = 0;
    FruitlessTwigStats stats_;
};

}  // namespace pickline::morphology
