// The whole evaluation: frames of the targets file paired with the truth's frames by index, each
// frame scored for lines and fruits, optionally the label maps, and the timing. Tool code.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "algorithms/core/error.hpp"
#include "tools/evaluate/close_shot_metrics.hpp"
#include "tools/evaluate/dataset.hpp"
#include "tools/evaluate/fruit_metrics.hpp"
#include "tools/evaluate/line_metrics.hpp"
#include "tools/evaluate/segmentation_metrics.hpp"
#include "tools/evaluate/targets_file.hpp"
#include "tools/evaluate/timing_metrics.hpp"

namespace pickline {

struct EvaluationOptions {
    // Gate of the line matching, mean endpoint-to-segment distance. 40 mm: wider than the 6 mm
    // hand-eye error (litchi long-close paper, Sec. 3.1) plus a depth error of tens of mm at 1 m,
    // narrower than the spacing of neighbouring bunches' branches.
    double maxLineDistance_mm = 40.0;
    // Gate of the fruit matching; 0 means each true fruit's radius (centre inside the fruit).
    double maxCentreDistance_mm = 0.0;
    // Score only the truth frames the targets file names (e.g. the firmware ran --frames N);
    // otherwise a truth frame with no targets line has all its truth missed.
    bool skipMissingFrames = false;
    // The close-shot success rule, applied to folders whose manifest says view "close".
    CloseShotOptions closeShot;
};

struct FrameAccounting {
    std::size_t truthFrames = 0;        // manifest frames carrying truth.json
    std::size_t targetLines = 0;        // lines of the targets file
    std::size_t scored = 0;             // truth frames counted in the metrics
    std::size_t errorFrames = 0;        // status "error": scored, truth all missed
    std::size_t missingFromTargets = 0; // truth frames with no targets line
    std::size_t withoutTruth = 0;       // targets lines for manifest frames without truth
    std::size_t unknownObjects = 0;     // truth objects of a kind not scored (skipped)
};

struct FrameError {
    std::int64_t frame = 0;
    std::string message;
};

struct EvaluationReport {
    EvaluationOptions options;
    FrameAccounting frames;
    LineReport lines;
    FruitReport fruits;
    std::optional<CloseShotReport> closeShot;  // view "close" folders only
    std::optional<SegmentationReport> segmentation;
    std::string segmentationNote;  // why there is none, or what was left out
    TimingReport timing;
    std::optional<FirmwareProfile> profile;
    std::vector<FrameError> errors;  // the firmware's messages of failed frames
};

// Lines and fruits. A targets line naming a frame the manifest lacks is an error naming the line.
Expected<EvaluationReport> evaluateTargets(const Dataset& truth,
                                           const std::vector<TargetsFrame>& targets,
                                           const EvaluationOptions& options);

// Adds IoU from `predDir`/<the truth's labels path> for every frame with truth labels. Frames
// whose predicted map is absent are left out and named in segmentationNote.
Status evaluateSegmentation(const Dataset& truth, const std::string& predDir,
                            EvaluationReport& report);

}  // namespace pickline
