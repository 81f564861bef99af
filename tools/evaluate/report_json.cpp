#include "tools/evaluate/report_json.hpp"

#include <cmath>
#include <fstream>

namespace pickline {
namespace {

using nlohmann::json;

json number(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

json summary(const Summary& s) {
    return {{"count", s.count}, {"mean", number(s.mean)},     {"std", number(s.std)},
            {"median", number(s.median)}, {"medad", number(s.medad)}, {"min", number(s.min)},
            {"max", number(s.max)}};
}

json optionalNumber(const std::optional<double>& x) { return x ? number(*x) : json(nullptr); }

json counts(const DetectionCounts& c) {
    return {{"expected", c.expected},
            {"predictions", c.predictions},
            {"ignored", c.ignored},
            {"true_positives", c.truePositives},
            {"false_positives", c.falsePositives},
            {"false_negatives", c.falseNegatives},
            {"duplicates", c.duplicates},
            {"precision", number(c.precision())},
            {"recall", number(c.recall())},
            {"f1", number(c.f1())}};
}

json lines(const LineReport& r) {
    json out = counts(r.counts);
    out["gate_mm"] = r.gate_mm;
    out["on_fruitless"] = r.onFruitless;
    out["litchi_paper_precision"] = number(r.litchiPaperPrecision());
    out["angle_deg"] = summary(r.angle_deg);
    out["distance_mm"] = summary(r.distance_mm);
    out["picking_point_error_mm"] = summary(r.pickingPointError_mm);
    json matches = json::array();
    for (const LineMatch& m : r.matches) {
        matches.push_back({{"frame", m.frame},
                           {"prediction", m.predictionId},
                           {"truth", m.truthId},
                           {"distance_mm", number(m.distance_mm)},
                           {"angle_deg", number(m.angle_deg)},
                           {"picking_point_error_mm", optionalNumber(m.pickingPointError_mm)}});
    }
    out["matches"] = std::move(matches);
    return out;
}

json fruits(const FruitReport& r) {
    json out = counts(r.counts);
    out["gate_mm"] = r.gate_mm > 0.0 ? json(r.gate_mm) : json("true_radius");
    out["position_error_mm"] = {
        {"x", summary(r.errorX_mm)}, {"y", summary(r.errorY_mm)}, {"z", summary(r.errorZ_mm)}};
    out["distance_mm"] = summary(r.distance_mm);
    out["diameter_error_mm"] = summary(r.diameterError_mm);
    out["pose_error_deg"] = summary(r.poseError_deg);
    out["pose_within_deg"] = {{"25", number(r.poseWithin25)},
                              {"35", number(r.poseWithin35)},
                              {"45", number(r.poseWithin45)}};
    out["matched_without_branch"] = r.matchedWithoutBranch;
    out["pose_unscored_hidden_branch"] = r.poseHiddenBranch;
    json matches = json::array();
    for (const FruitMatch& m : r.matches) {
        matches.push_back({{"frame", m.frame},
                           {"prediction", m.predictionId},
                           {"truth", m.truthId},
                           {"error_mm", {m.error_mm.x(), m.error_mm.y(), m.error_mm.z()}},
                           {"distance_mm", number(m.distance_mm)},
                           {"diameter_error_mm", optionalNumber(m.diameterError_mm)},
                           {"pose_error_deg", optionalNumber(m.poseError_deg)},
                           {"no_branch", m.noBranch}});
    }
    out["matches"] = std::move(matches);
    return out;
}

json closeShot(const CloseShotReport& r) {
    json counts = json::object();
    for (int c = 0; c < kCloseShotCategories; ++c) {
        counts[closeShotCategoryName(static_cast<CloseShotCategory>(c))] = r.counts[c];
    }
    json frames = json::array();
    for (const CloseShotResult& s : r.results) {
        frames.push_back({{"frame", s.frame},
                          {"category", closeShotCategoryName(s.category)},
                          {"success", closeShotSuccess(s.category)},
                          {"bunch", s.bunchId},
                          {"stem", s.stemId},
                          {"main_fork", s.mainForkId ? json(*s.mainForkId) : json(nullptr)},
                          {"prediction", s.predictionId ? json(*s.predictionId) : json(nullptr)},
                          {"angle_deg", optionalNumber(s.angle_deg)},
                          {"pick_distance_mm", optionalNumber(s.pickDistance_mm)},
                          {"coverage", optionalNumber(s.coverage)},
                          {"overhang_mm", optionalNumber(s.overhang_mm)}});
    }
    const CloseShotOptions& o = r.options;
    return {{"max_pick_distance_mm", o.maxPickDistance_mm},
            {"max_angle_deg", o.maxAngle_deg},
            {"min_coverage", o.minCoverage},
            {"max_overhang_mm", o.maxOverhang_mm},
            {"scored", r.scored},
            {"without_stem", r.withoutStem},
            {"hidden_stem", r.hiddenStem},
            {"successes", r.successes},
            {"success_rate", number(r.successRate())},
            {"categories", std::move(counts)},
            {"angle_deg", summary(r.angle_deg)},
            {"pick_distance_mm", summary(r.pickDistance_mm)},
            {"frames", std::move(frames)}};
}

json segmentation(const SegmentationReport& r) {
    json iou = json::object();
    for (int c = 0; c < kLabelCount; ++c) {
        if (isScoredClass(c)) iou[labelName(static_cast<std::uint8_t>(c))] = number(r.iou[static_cast<std::size_t>(c)]);
    }
    json confusion = json::array();
    for (const auto& row : r.confusion) confusion.push_back(row);
    return {{"frames", r.frames},
            {"pixels", r.pixels},
            {"iou", std::move(iou)},
            {"miou", number(r.miou)},
            {"miou_foreground", number(r.miouForeground)},
            {"pixel_accuracy", number(r.pixelAccuracy)},
            {"confusion", std::move(confusion)}};
}

json timing(const TimingReport& r) {
    json stages = json::object();
    for (const StageTiming& s : r.stages) {
        stages[s.name] = {{"count", s.us.count},
                          {"min_us", number(s.us.min)},
                          {"median_us", number(s.us.median)},
                          {"p99_us", number(s.us.p99)},
                          {"max_us", number(s.us.max)}};
    }
    return {{"stages", std::move(stages)}};
}

json profile(const FirmwareProfile& p) {
    json stages = json::object();
    for (const ProfileStage& s : p.stages) {
        stages[s.name] = {{"count", s.count},
                          {"min_us", s.min_us},
                          {"median_us", s.median_us},
                          {"p99_us", s.p99_us},
                          {"max_us", s.max_us}};
    }
    return {{"stages", std::move(stages)},
            {"frames",
             {{"captured", p.captured},
              {"processed", p.processed},
              {"errors", p.errors},
              {"dropped", p.dropped}}}};
}

}  // namespace

nlohmann::json reportToJson(const EvaluationReport& report) {
    const EvaluationOptions& o = report.options;
    json out;
    out["format"] = "pickline-evaluation";
    out["version"] = 1;
    out["options"] = {{"max_line_distance_mm", o.maxLineDistance_mm},
                      {"max_centre_distance_mm",
                       o.maxCentreDistance_mm > 0.0 ? json(o.maxCentreDistance_mm) : json("true_radius")},
                      {"skip_missing_frames", o.skipMissingFrames}};
    const FrameAccounting& f = report.frames;
    out["frames"] = {{"truth", f.truthFrames},
                     {"target_lines", f.targetLines},
                     {"scored", f.scored},
                     {"errors", f.errorFrames},
                     {"missing_from_targets", f.missingFromTargets},
                     {"without_truth", f.withoutTruth},
                     {"unknown_objects", f.unknownObjects}};
    json errors = json::array();
    for (const FrameError& e : report.errors) errors.push_back({{"frame", e.frame}, {"message", e.message}});
    out["frame_errors"] = std::move(errors);
    out["lines"] = lines(report.lines);
    out["fruits"] = fruits(report.fruits);
    out["close_shot"] = report.closeShot ? closeShot(*report.closeShot) : json(nullptr);
    out["segmentation"] = report.segmentation ? segmentation(*report.segmentation) : json(nullptr);
    out["segmentation_note"] = report.segmentationNote;
    out["timing"] = timing(report.timing);
    out["profile"] = report.profile ? profile(*report.profile) : json(nullptr);
    return out;
}

Status writeReportJson(const std::string& path, const EvaluationReport& report) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    if (!out) {
        return PICKLINE_FAIL(ErrorCode::kIo, "%s: cannot create the file", path.c_str());
    }
    // error_handler replace: a malformed UTF-8 message from a targets file cannot throw here.
    out << reportToJson(report).dump(2, ' ', false, nlohmann::json::error_handler_t::replace)
        << '\n';
    if (!out) return PICKLINE_FAIL(ErrorCode::kIo, "%s: write failed", path.c_str());
    return {};
}

}  // namespace pickline
