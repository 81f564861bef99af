#include "tools/evaluate/evaluate_cli.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>

#include "tools/evaluate/evaluation.hpp"
#include "tools/evaluate/report_json.hpp"
#include "tools/evaluate/report_table.hpp"

namespace pickline {
namespace {

constexpr const char* kHelp = R"(usage: pickline-evaluate --truth DIR --targets FILE [options]

Scores the firmware's targets (JSON lines, REPLAY-FORMAT.md) against the ground truth of a replay
folder with the papers' metrics, prints a table, and writes every figure as JSON with --json.

  --truth DIR                  replay folder: manifest.json and each frame's truth.json
  --targets FILE               the firmware's --targets-out file
  --json FILE                  write the full report as JSON (keys in docs/evaluation.md)
  --pred-labels DIR            predicted label maps, DIR/<the truth's labels path>
                               (frames/NNNNNN.labels.png); without it IoU is not scored
  --profile FILE               the firmware's profile JSON, shown with the timing
  --max-line-distance-mm D     line gate, default 40
  --max-centre-distance-mm D   fruit gate; default: each true fruit's radius
  --skip-missing-frames        score only the truth frames the targets file names
  --close-max-pick-mm D        close shot (view close): picking point within D mm of the
                               true stem segment, default 10
  --close-max-angle-deg A      close shot: line within A degrees of the true stem, default 25
  --close-min-coverage C       close shot: "too short" below this share of the stem, default 0.6
  --close-max-overhang-mm D    close shot: "too long" past an end of the stem by D, default 5
  --help                       this text

Matching, per frame, one to one: predictions are assigned to the visible truth (visible_px > 0)
so that the most pairs are matched and then their total cost is least (Hungarian method); a pair
is allowed only within the gate. Lines: fruit-bearing branches, cost = mean of the four distances
from each segment's endpoints to the other segment. Fruits: cost = centre distance. Predictions
left over that fall within the gate of hidden truth (visible_px = 0) are ignored (neither true nor
false positives); all others are false positives, so a duplicate of a found object is one false
positive. precision = TP / (predictions - ignored), undefined ("-", null) with no predictions;
recall = TP / visible truth, undefined with no truth. A frame with status "error" or with no
targets line has all its truth missed (unless --skip-missing-frames for the latter).

Close shot (folders with view "close", litchi long/close paper Sec. 3.3.3): each frame's first
line against the fruit-bearing stem of the bunch nearest the optical axis, in the paper's
categories: correct, too long or short, intermittent (successes) and offset, not found
(failures); docs/evaluation.md has the rule.
)";

struct Arguments {
    std::string truth;
    std::string targets;
    std::string json;
    std::string predLabels;
    std::string profile;
    EvaluationOptions options;
    bool help = false;
};

bool parseDistance(const char* text, double& out) {
    errno = 0;
    char* end = nullptr;
    const double v = std::strtod(text, &end);
    if (errno != 0 || end == text || *end != '\0' || !std::isfinite(v) || v <= 0.0) return false;
    out = v;
    return true;
}

// Returns an empty string on success, else the usage error.
std::string parseArguments(int argc, const char* const* argv, Arguments& a) {
    for (int i = 1; i < argc; ++i) {
        const std::string flag = argv[i];
        if (flag == "--help" || flag == "-h") {
            a.help = true;
            continue;
        }
        if (flag == "--skip-missing-frames") {
            a.options.skipMissingFrames = true;
            continue;
        }
        if (i + 1 >= argc) return flag + " needs a value (or is unknown)";
        const char* value = argv[++i];
        if (flag == "--truth") {
            a.truth = value;
        } else if (flag == "--targets") {
            a.targets = value;
        } else if (flag == "--json") {
            a.json = value;
        } else if (flag == "--pred-labels") {
            a.predLabels = value;
        } else if (flag == "--profile") {
            a.profile = value;
        } else if (flag == "--max-line-distance-mm") {
            if (!parseDistance(value, a.options.maxLineDistance_mm)) {
                return flag + ": '" + value + "' is not a positive number of mm";
            }
        } else if (flag == "--close-max-pick-mm") {
            if (!parseDistance(value, a.options.closeShot.maxPickDistance_mm)) {
                return flag + ": '" + value + "' is not a positive number of mm";
            }
        } else if (flag == "--close-max-angle-deg") {
            if (!parseDistance(value, a.options.closeShot.maxAngle_deg) || a.options.closeShot.maxAngle_deg > 90.0) {
                return flag + ": '" + value + "' is not an angle in (0, 90] degrees";
            }
        } else if (flag == "--close-min-coverage") {
            if (!parseDistance(value, a.options.closeShot.minCoverage) || a.options.closeShot.minCoverage > 1.0) {
                return flag + ": '" + value + "' is not a share in (0, 1]";
            }
        } else if (flag == "--close-max-overhang-mm") {
            if (!parseDistance(value, a.options.closeShot.maxOverhang_mm)) {
                return flag + ": '" + value + "' is not a positive number of mm";
            }
        } else if (flag == "--max-centre-distance-mm") {
            if (!parseDistance(value, a.options.maxCentreDistance_mm)) {
                return flag + ": '" + value + "' is not a positive number of mm";
            }
        } else {
            return "unknown option " + flag;
        }
    }
    if (a.help) return {};
    if (a.truth.empty()) return "--truth DIR is required";
    if (a.targets.empty()) return "--targets FILE is required";
    return {};
}

Expected<EvaluationReport> evaluate(const Arguments& a) {
    auto truth = loadDataset(a.truth);
    if (!truth) return std::unexpected(truth.error());
    auto targets = readTargetsFile(a.targets);
    if (!targets) return std::unexpected(targets.error());
    auto report = evaluateTargets(*truth, *targets, a.options);
    if (!report) return std::unexpected(report.error());
    if (!a.predLabels.empty()) PICKLINE_TRY(evaluateSegmentation(*truth, a.predLabels, *report));
    if (!a.profile.empty()) {
        auto profile = readProfileFile(a.profile);
        if (!profile) return std::unexpected(profile.error());
        report->profile = std::move(*profile);
    }
    return report;
}

}  // namespace

int runEvaluate(int argc, const char* const* argv, std::FILE* out, std::FILE* err) {
    Arguments args;
    const std::string usage = parseArguments(argc, argv, args);
    if (!usage.empty()) {
        std::fprintf(err, "pickline-evaluate: %s (see --help)\n", usage.c_str());
        return 2;
    }
    if (args.help) {
        std::fputs(kHelp, out);
        return 0;
    }
    auto report = evaluate(args);
    if (!report) {
        std::fprintf(err, "pickline-evaluate: %s\n", report.error().message());
        return 1;
    }
    std::fputs(formatReportTable(*report).c_str(), out);
    if (!args.json.empty()) {
        const Status written = writeReportJson(args.json, *report);
        if (!written) {
            std::fprintf(err, "pickline-evaluate: %s\n", written.error().message());
            return 1;
        }
    }
    return 0;
}

}  // namespace pickline
