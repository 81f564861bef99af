// Per-class IoU and mIoU of predicted label maps against the truth's (litchi eq. 6), summed over
// the whole dataset: p_ij counts pixels of true class i predicted as class j, and
// IoU_i = p_ii / (sum_j p_ij + sum_j p_ji - p_ii).
//
// Leaf (3) is folded into background (0) on both sides, as a three-class segmenter treats it
// (REPLAY-FORMAT.md). The scored classes are background, fruit, twig, and the close-view bunch
// and bifurcate stem; a class that occurs in neither truth nor prediction has no IoU and is left
// out of the means. Tool code: may allocate.
#pragma once

#include <array>
#include <cstdint>

#include "algorithms/core/error.hpp"
#include "algorithms/core/image_view.hpp"
#include "algorithms/core/labels.hpp"

namespace pickline {

struct SegmentationReport {
    std::size_t frames = 0;
    std::uint64_t pixels = 0;
    std::array<std::array<std::uint64_t, kLabelCount>, kLabelCount> confusion{};  // [true][pred]
    std::array<double, kLabelCount> iou{};  // NaN where the class never occurs; leaf always NaN
    double miou = 0.0;            // mean over the scored classes that occur (eq. 6, n of them)
    double miouForeground = 0.0;  // the same without background, as litchi Table 1 averages
    double pixelAccuracy = 0.0;
};

// Label folded for scoring: leaf becomes background; everything else stays.
std::uint8_t scoredLabel(std::uint8_t label) noexcept;
bool isScoredClass(int label) noexcept;

class SegmentationScorer {
public:
    // Fails when the sizes differ or a label is outside 0..5; `what` names the frame.
    Status add(ConstLabelView truth, ConstLabelView predicted, const char* what);
    SegmentationReport report() const;

private:
    SegmentationReport sums_;
};

}  // namespace pickline
