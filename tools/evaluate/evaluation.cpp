#include "tools/evaluate/evaluation.hpp"

#include <filesystem>
#include <map>

#include "tools/evaluate/png_images.hpp"

namespace pickline {

Expected<EvaluationReport> evaluateTargets(const Dataset& truth,
                                           const std::vector<TargetsFrame>& targets,
                                           const EvaluationOptions& options) {
    EvaluationReport report;
    report.options = options;
    report.frames.targetLines = targets.size();
    std::map<std::int64_t, const TargetsFrame*> byFrame;
    for (const TargetsFrame& t : targets) {
        const DatasetFrame* frame = truth.find(t.frame);
        if (frame == nullptr) {
            return PICKLINE_FAIL(ErrorCode::kNotFound,
                                 "targets line %d: frame %lld is not in %s/manifest.json",
                                 t.lineNumber, static_cast<long long>(t.frame), truth.dir.c_str());
        }
        if (!frame->truth) ++report.frames.withoutTruth;
        byFrame[t.frame] = &t;
    }
    LineScorer lines(options.maxLineDistance_mm);
    FruitScorer fruits(options.maxCentreDistance_mm);
    const bool closeView = truth.manifest.view == "close";
    CloseShotScorer closeShot(options.closeShot);
    for (const DatasetFrame& frame : truth.frames) {
        if (!frame.truth) continue;
        ++report.frames.truthFrames;
        report.frames.unknownObjects += static_cast<std::size_t>(frame.truth->unknownObjects);
        const auto it = byFrame.find(frame.index);
        const TargetsFrame* predicted = it == byFrame.end() ? nullptr : it->second;
        if (predicted == nullptr) {
            ++report.frames.missingFromTargets;
            if (options.skipMissingFrames) continue;
        } else if (!predicted->ok) {
            ++report.frames.errorFrames;
            report.errors.push_back({frame.index, predicted->error});
            predicted = nullptr;  // a failed frame's truth is all missed
        }
        ++report.frames.scored;
        lines.addFrame(*frame.truth, predicted);
        fruits.addFrame(*frame.truth, predicted);
        if (closeView) closeShot.addFrame(*frame.truth, predicted);
    }
    if (closeView) report.closeShot = closeShot.report();
    report.lines = lines.report();
    report.fruits = fruits.report();
    report.timing = timingFromTargets(targets);
    report.segmentationNote = "no --pred-labels given: segmentation not scored";
    return report;
}

Status evaluateSegmentation(const Dataset& truth, const std::string& predDir,
                            EvaluationReport& report) {
    SegmentationScorer scorer;
    std::size_t missing = 0;
    std::string firstMissing;
    for (const DatasetFrame& frame : truth.frames) {
        if (frame.labels.empty()) continue;
        const std::string predicted = predDir + "/" + frame.labels;
        if (!std::filesystem::exists(predicted)) {
            if (missing++ == 0) firstMissing = predicted;
            continue;
        }
        auto truthImage = readLabelPng(truth.path(frame.labels));
        if (!truthImage) return std::unexpected(truthImage.error());
        auto predImage = readLabelPng(predicted);
        if (!predImage) return std::unexpected(predImage.error());
        PICKLINE_TRY(scorer.add(truthImage->view(), predImage->view(), predicted.c_str()));
    }
    report.segmentation = scorer.report();
    report.segmentationNote = "leaf (3) counted as background";
    if (missing > 0) {
        report.segmentationNote += "; " + std::to_string(missing) +
                                   " frame(s) without a predicted label map left out, first " +
                                   firstMissing;
    }
    if (report.segmentation->frames == 0) {
        report.segmentationNote += "; no frame scored";
    }
    return {};
}

}  // namespace pickline
