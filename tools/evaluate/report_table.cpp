#include "tools/evaluate/report_table.hpp"

#include <cmath>
#include <cstdarg>
#include <cstdio>

namespace pickline {
namespace {

void add(std::string& out, const char* format, ...) __attribute__((format(printf, 2, 3)));
void add(std::string& out, const char* format, ...) {
    char buffer[512];
    va_list args;
    va_start(args, format);
    std::vsnprintf(buffer, sizeof buffer, format, args);
    va_end(args);
    out += buffer;
}

std::string fixed(double x, int decimals) {
    if (!std::isfinite(x)) return "-";
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%.*f", decimals, x);
    return buffer;
}

void detection(std::string& out, const DetectionCounts& c) {
    add(out, "  truth %zu  predicted %zu  TP %zu  FP %zu (%zu duplicate)  FN %zu  ignored %zu\n",
        c.expected, c.predictions, c.truePositives, c.falsePositives, c.duplicates,
        c.falseNegatives, c.ignored);
    add(out, "  precision %s  recall %s  F1 %s\n", fixed(c.precision(), 4).c_str(),
        fixed(c.recall(), 4).c_str(), fixed(c.f1(), 4).c_str());
}

void medianRow(std::string& out, const char* label, const Summary& s, const char* unit) {
    add(out, "  %-30s median %8s  MEDAD %7s  mean %8s  std %7s  max %8s %s  (n=%zu)\n", label,
        fixed(s.median, 2).c_str(), fixed(s.medad, 2).c_str(), fixed(s.mean, 2).c_str(),
        fixed(s.std, 2).c_str(), fixed(s.max, 2).c_str(), unit, s.count);
}

void lineSection(std::string& out, const LineReport& r) {
    add(out, "\npicking lines  (gate %.1f mm, mean endpoint-to-segment distance)\n", r.gate_mm);
    detection(out, r.counts);
    add(out, "  false positives on fruitless branches %zu\n", r.onFruitless);
    add(out, "  litchi-paper precision (TP / true fruit strings) %s\n",
        fixed(r.litchiPaperPrecision(), 4).c_str());
    medianRow(out, "angle error (litchi eq. 7)", r.angle_deg, "deg");
    medianRow(out, "segment distance", r.distance_mm, "mm");
    medianRow(out, "picking-point error", r.pickingPointError_mm, "mm");
}

void closeShotSection(std::string& out, const CloseShotReport& r) {
    const CloseShotOptions& o = r.options;
    add(out, "\nclose shot  (litchi long/close Sec. 3.3.3: pick within %.1f mm of the true stem, angle within "
        "%.1f deg; too short below %.0f %% coverage, too long past %.1f mm)\n",
        o.maxPickDistance_mm, o.maxAngle_deg, 100.0 * o.minCoverage, o.maxOverhang_mm);
    add(out, "  frames %zu  success %zu  success rate %s  (no stem in truth %zu, stem hidden %zu)\n", r.scored,
        r.successes, fixed(r.successRate(), 4).c_str(), r.withoutStem, r.hiddenStem);
    add(out, "  correct %zu  too long or short %zu  intermittent %zu  | offset %zu  not found %zu\n",
        r.count(CloseShotCategory::kCorrect), r.count(CloseShotCategory::kTooLongOrShort),
        r.count(CloseShotCategory::kIntermittent), r.count(CloseShotCategory::kOffset),
        r.count(CloseShotCategory::kNotFound));
    medianRow(out, "angle error", r.angle_deg, "deg");
    medianRow(out, "picking point to true stem", r.pickDistance_mm, "mm");
}

void fruitSection(std::string& out, const FruitReport& r) {
    if (r.gate_mm > 0.0) {
        add(out, "\nfruits  (gate %.1f mm centre distance)\n", r.gate_mm);
    } else {
        add(out, "\nfruits  (gate: centre within the true radius)\n");
    }
    detection(out, r.counts);
    medianRow(out, "x error (citrus eq. 8-9)", r.errorX_mm, "mm");
    medianRow(out, "y error", r.errorY_mm, "mm");
    medianRow(out, "z error", r.errorZ_mm, "mm");
    medianRow(out, "centre distance", r.distance_mm, "mm");
    medianRow(out, "diameter error", r.diameterError_mm, "mm");
    medianRow(out, "pose error (guava eq. 6-7, MAD)", r.poseError_deg, "deg");
    add(out, "  pose error within 25/35/45 deg: %s / %s / %s\n", fixed(r.poseWithin25, 3).c_str(),
        fixed(r.poseWithin35, 3).c_str(), fixed(r.poseWithin45, 3).c_str());
    add(out, "  matched without a mother branch %zu, pose not scored (mother branch hidden) %zu\n",
        r.matchedWithoutBranch, r.poseHiddenBranch);
}

void segmentationSection(std::string& out, const EvaluationReport& report) {
    add(out, "\nsegmentation  (litchi eq. 6)\n");
    if (!report.segmentation) {
        add(out, "  %s\n", report.segmentationNote.c_str());
        return;
    }
    const SegmentationReport& s = *report.segmentation;
    add(out, "  frames %zu  pixels %llu  (%s)\n", s.frames,
        static_cast<unsigned long long>(s.pixels), report.segmentationNote.c_str());
    add(out, "  IoU");
    for (int c = 0; c < kLabelCount; ++c) {
        if (!isScoredClass(c)) continue;
        add(out, "  %s %s", labelName(static_cast<std::uint8_t>(c)),
            fixed(s.iou[static_cast<std::size_t>(c)], 4).c_str());
    }
    add(out, "\n  mIoU %s  mIoU without background %s  pixel accuracy %s\n",
        fixed(s.miou, 4).c_str(), fixed(s.miouForeground, 4).c_str(),
        fixed(s.pixelAccuracy, 4).c_str());
}

void timingSection(std::string& out, const EvaluationReport& report) {
    add(out, "\ntiming  (stage_us of the targets lines, us)\n");
    if (report.timing.stages.empty()) add(out, "  no stage_us in the targets\n");
    for (const StageTiming& s : report.timing.stages) {
        add(out, "  %-24s n %6zu  min %10s  median %10s  p99 %10s  max %10s\n", s.name.c_str(),
            s.us.count, fixed(s.us.min, 0).c_str(), fixed(s.us.median, 0).c_str(),
            fixed(s.us.p99, 0).c_str(), fixed(s.us.max, 0).c_str());
    }
    if (!report.profile) return;
    const FirmwareProfile& p = *report.profile;
    add(out, "firmware profile  (frames captured %lld, processed %lld, errors %lld, dropped %lld)\n",
        static_cast<long long>(p.captured), static_cast<long long>(p.processed),
        static_cast<long long>(p.errors), static_cast<long long>(p.dropped));
    for (const ProfileStage& s : p.stages) {
        add(out, "  %-24s n %6lld  min %10.0f  median %10.0f  p99 %10.0f  max %10.0f\n",
            s.name.c_str(), static_cast<long long>(s.count), s.min_us, s.median_us, s.p99_us,
            s.max_us);
    }
}

}  // namespace

std::string formatReportTable(const EvaluationReport& report) {
    std::string out;
    const FrameAccounting& f = report.frames;
    add(out,
        "frames: %zu with truth, %zu targets lines, %zu scored; %zu failed (truth missed), %zu "
        "missing from the targets (%s), %zu targets lines without truth\n",
        f.truthFrames, f.targetLines, f.scored, f.errorFrames, f.missingFromTargets,
        report.options.skipMissingFrames ? "skipped" : "truth missed", f.withoutTruth);
    if (f.unknownObjects > 0) {
        add(out, "  %zu truth object(s) of a kind the evaluator does not score were skipped\n",
            f.unknownObjects);
    }
    for (const FrameError& e : report.errors) {
        add(out, "  frame %lld failed: %s\n", static_cast<long long>(e.frame), e.message.c_str());
    }
    lineSection(out, report.lines);
    if (report.closeShot) closeShotSection(out, *report.closeShot);
    fruitSection(out, report.fruits);
    segmentationSection(out, report);
    timingSection(out, report);
    return out;
}

}  // namespace pickline
