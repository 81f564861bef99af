// Detection counts and the ratios the papers report: precision = TP / detections, recall =
// TP / objects in the images, F1 = 2PR / (P + R) (citrus Sec. 3.1, guava Sec. 3.1).
#pragma once

#include <cstddef>

namespace pickline {

struct DetectionCounts {
    std::size_t expected = 0;        // visible truth objects (visible_px > 0)
    std::size_t predictions = 0;     // every prediction of the scored frames
    std::size_t ignored = 0;         // predictions matched to hidden truth: neither TP nor FP
    std::size_t truePositives = 0;
    std::size_t falsePositives = 0;
    std::size_t falseNegatives = 0;
    std::size_t duplicates = 0;      // false positives inside the gate of an already matched truth

    // TP / (predictions - ignored); NaN (undefined) when nothing was predicted.
    double precision() const;
    // TP / expected; NaN (undefined) when there is no visible truth.
    double recall() const;
    // NaN when precision or recall is undefined; 0 when both are 0.
    double f1() const;

    DetectionCounts& operator+=(const DetectionCounts& other);
};

}  // namespace pickline
