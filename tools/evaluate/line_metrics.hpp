// Scoring of picking lines against the truth's fruit-bearing branches, frame by frame.
//
// Matching rule (docs/evaluation.md): per frame, predicted lines are assigned one to one to the
// visible fruit-bearing branches (visible_px > 0) by segmentDistance_mm, pairs farther than the
// gate refused, most pairs first and least total distance second (assignment.hpp). Predictions
// left over are then matched the same way to hidden fruit-bearing branches (visible_px == 0):
// those are "ignored", neither true nor false positives. The rest are false positives; among them
// those inside the gate of a matched branch are counted as duplicates and those inside the gate
// of a fruitless branch as "on fruitless branches". Tool code: may allocate.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "tools/evaluate/detection_counts.hpp"
#include "tools/evaluate/statistics.hpp"
#include "tools/evaluate/targets_file.hpp"
#include "tools/evaluate/truth.hpp"

namespace pickline {

struct LineMatch {
    std::int64_t frame = 0;
    std::int64_t predictionId = 0;
    std::int64_t truthId = 0;
    double distance_mm = 0.0;   // segmentDistance_mm, the matching cost
    double angle_deg = 0.0;     // litchi eq. 7, acute
    std::optional<double> pickingPointError_mm;  // when both carry a picking point
};

struct LineReport {
    double gate_mm = 0.0;
    DetectionCounts counts;
    std::size_t onFruitless = 0;   // false positives inside the gate of a fruitless branch
    Summary angle_deg;             // over matched pairs (litchi Table 3: median and std)
    Summary distance_mm;
    Summary pickingPointError_mm;
    std::vector<LineMatch> matches;

    // The litchi paper's own "precision": TP / number of true fruit strings (Sec. III-B-2),
    // which is the recall above. NaN without visible truth.
    double litchiPaperPrecision() const { return counts.recall(); }
};

class LineScorer {
public:
    explicit LineScorer(double gate_mm) : gate_mm_(gate_mm) {}

    // `truth` may be empty of branches; `predicted` null for a frame with no usable targets
    // (missing from the file or failed): its visible truth is then all missed.
    void addFrame(const TruthFrame& truth, const TargetsFrame* predicted);
    LineReport report() const;

private:
    double gate_mm_;
    DetectionCounts counts_;
    std::size_t onFruitless_ = 0;
    std::vector<LineMatch> matches_;
};

// The direction of a predicted line: p1 - p0, or its "direction" when the endpoints coincide.
Eigen::Vector3d predictedDirection(const PredictedLine& line);

}  // namespace pickline
