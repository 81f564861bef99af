// Scoring of fruits against the truth's fruits, frame by frame.
//
// Matching rule (docs/evaluation.md): per frame, predicted fruits are assigned one to one to the
// visible truth fruits (visible_px > 0) by centre distance, a pair allowed when the distance is
// at most the gate: the true fruit's radius by default (the predicted centre lies inside the true
// fruit), or a fixed distance when one is given. Most pairs first, least total distance second.
// Leftover predictions matched the same way to hidden fruits are ignored; the rest are false
// positives (duplicates when inside the gate of a matched fruit). The pose of a matched fruit is
// scored when both carry one and the true mother branch is not hidden. Tool code: may allocate.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "tools/evaluate/detection_counts.hpp"
#include "tools/evaluate/statistics.hpp"
#include "tools/evaluate/targets_file.hpp"
#include "tools/evaluate/truth.hpp"

namespace pickline {

struct FruitMatch {
    std::int64_t frame = 0;
    std::int64_t predictionId = 0;
    std::int64_t truthId = 0;
    Eigen::Vector3d error_mm = Eigen::Vector3d::Zero();  // predicted - true centre, per axis
    double distance_mm = 0.0;
    std::optional<double> diameterError_mm;  // 2 (r_predicted - r_true), when a radius is given
    std::optional<double> poseError_deg;     // guava eq. 6, when both carry a pose (see below)
    bool noBranch = false;                   // the prediction has no mother branch (branch -1)
};

struct FruitReport {
    double gate_mm = 0.0;  // 0: the true radius
    DetectionCounts counts;
    Summary errorX_mm;     // citrus eq. 8-9: median is MEDE, medad is MEDAD
    Summary errorY_mm;
    Summary errorZ_mm;
    Summary distance_mm;
    Summary diameterError_mm;
    Summary poseError_deg;  // guava eq. 7: median is MEDE, medad is MAD
    // Share of pose errors within 25, 35 and 45 degrees (guava Table 4); NaN without poses.
    double poseWithin25 = 0.0;
    double poseWithin35 = 0.0;
    double poseWithin45 = 0.0;
    // Matched fruits whose true mother branch is in the frame but hidden (visible_px 0): their
    // pose is not scored, as the guava paper measures poses only where the branch is visible
    // (Sec. 3.2).
    std::size_t poseHiddenBranch = 0;
    // Matched fruits predicted without a mother branch (branch -1, the firmware's "no branch"
    // flag); their pose (the reversed viewing ray) is scored like any other.
    std::size_t matchedWithoutBranch = 0;
    std::vector<FruitMatch> matches;
};

class FruitScorer {
public:
    // gate_mm <= 0 gates each pair by the true fruit's radius.
    explicit FruitScorer(double gate_mm) : gate_mm_(gate_mm) {}

    void addFrame(const TruthFrame& truth, const TargetsFrame* predicted);
    FruitReport report() const;

private:
    double gateFor(const TruthFruit& truth) const;

    double gate_mm_;
    DetectionCounts counts_;
    std::size_t poseHiddenBranch_ = 0;
    std::vector<FruitMatch> matches_;
};

}  // namespace pickline
