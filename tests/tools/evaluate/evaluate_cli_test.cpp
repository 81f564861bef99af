#include "tools/evaluate/evaluate_cli.hpp"

#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/tools/evaluate/replay_folder.hpp"

namespace pickline {
namespace {

using test::ReplayFolder;
using test::runCli;

constexpr const char* kFrame0 = R"({ "frame": 0, "objects": [
  { "id": 1, "kind": "branch", "fruit_bearing": true,
    "line": { "p0_mm": [0, 0, 800], "p1_mm": [100, 0, 800] }, "picking_point_mm": [50, 0, 800],
    "visible_px": 300, "fruits": [7] },
  { "id": 7, "kind": "fruit", "centre_mm": [50, 30, 800], "radius_mm": 15, "branch": 1,
    "pose": [0, 1, 0], "visible_px": 200 } ] })";

constexpr const char* kFrame1 = R"({ "frame": 1, "objects": [
  { "id": 1, "kind": "branch", "fruit_bearing": true,
    "line": { "p0_mm": [0, 0, 700], "p1_mm": [0, 100, 700] }, "visible_px": 300 } ] })";

nlohmann::json readJson(const std::string& path) {
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    return nlohmann::json::parse(text.str(), nullptr, false);
}

class EvaluateCli : public ::testing::Test {
protected:
    void SetUp() override {
        folder_.addFrame(0, kFrame0);
        folder_.addFrame(1, kFrame1);
        folder_.addFrame(2, "");  // no truth
        folder_.finish();
    }
    test::CliResult run(const std::string& targets, std::vector<std::string> extra = {}) {
        folder_.writeText("targets.jsonl", targets);
        std::vector<std::string> args = {"--truth", folder_.dir(), "--targets",
                                         folder_.path("targets.jsonl"), "--json",
                                         folder_.path("report.json")};
        args.insert(args.end(), extra.begin(), extra.end());
        return runCli(runEvaluate, args);
    }
    nlohmann::json report() { return readJson(folder_.path("report.json")); }

    ReplayFolder folder_;
};

constexpr const char* kTargets =
    R"({ "frame": 0, "t_us": 0, "status": "ok", "lines": [ { "id": 0, "p0_mm": [0, 0, 800],)"
    R"( "p1_mm": [100, 0, 800], "picking_point_mm": [53, 4, 800] } ],)"
    R"( "fruits": [ { "id": 0, "centre_mm": [52, 29, 806], "radius_mm": 16, "pose": [0, 1, 0] } ],)"
    R"( "stage_us": { "segmentation": 1500, "lines": 500 } })"
    "\n"
    R"({ "frame": 1, "t_us": 33333, "status": "error", "error": "depth frame truncated",)"
    R"( "stage_us": { "segmentation": 1700 } })"
    "\n"
    R"({ "frame": 2, "t_us": 66666, "status": "ok", "lines": [] })"
    "\n";

TEST_F(EvaluateCli, ScoresAFolderAndWritesEveryFigure) {
    const auto r = run(kTargets);
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json j = report();
    ASSERT_FALSE(j.is_discarded());
    EXPECT_EQ(j["frames"]["truth"], 2);
    EXPECT_EQ(j["frames"]["scored"], 2);
    EXPECT_EQ(j["frames"]["errors"], 1);
    EXPECT_EQ(j["frames"]["without_truth"], 1);
    EXPECT_EQ(j["frames"]["unknown_objects"], 0);
    EXPECT_EQ(j["frame_errors"][0]["message"], "depth frame truncated");
    const auto& lines = j["lines"];
    EXPECT_EQ(lines["expected"], 2);
    EXPECT_EQ(lines["true_positives"], 1);
    EXPECT_EQ(lines["false_negatives"], 1);  // the failed frame's branch
    EXPECT_EQ(lines["precision"], 1.0);
    EXPECT_EQ(lines["recall"], 0.5);
    EXPECT_EQ(lines["litchi_paper_precision"], 0.5);
    EXPECT_EQ(lines["angle_deg"]["median"], 0.0);
    EXPECT_EQ(lines["picking_point_error_mm"]["median"], 5.0);
    const auto& fruits = j["fruits"];
    EXPECT_EQ(fruits["true_positives"], 1);
    EXPECT_EQ(fruits["gate_mm"], "true_radius");
    EXPECT_EQ(fruits["position_error_mm"]["x"]["median"], 2.0);
    EXPECT_EQ(fruits["position_error_mm"]["y"]["median"], -1.0);
    EXPECT_EQ(fruits["position_error_mm"]["z"]["median"], 6.0);
    EXPECT_EQ(fruits["diameter_error_mm"]["median"], 2.0);
    EXPECT_EQ(fruits["pose_error_deg"]["median"], 0.0);
    EXPECT_TRUE(j["segmentation"].is_null());
    EXPECT_EQ(j["timing"]["stages"]["segmentation"]["count"], 2);
    EXPECT_EQ(j["timing"]["stages"]["segmentation"]["median_us"], 1600.0);
    EXPECT_EQ(j["timing"]["stages"]["total"]["max_us"], 2000.0);
    EXPECT_NE(r.out.find("angle error (litchi eq. 7)"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("frame 1 failed: depth frame truncated"), std::string::npos) << r.out;
}

TEST_F(EvaluateCli, NoPredictionsAtAllLeavePrecisionUndefined) {
    const auto r = run(
        "{ \"frame\": 0, \"t_us\": 0, \"status\": \"ok\" }\n"
        "{ \"frame\": 1, \"t_us\": 1, \"status\": \"ok\" }\n");
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json j = report();
    EXPECT_TRUE(j["lines"]["precision"].is_null());
    EXPECT_EQ(j["lines"]["recall"], 0.0);
    EXPECT_TRUE(j["lines"]["f1"].is_null());
    EXPECT_TRUE(j["lines"]["angle_deg"]["median"].is_null());
    EXPECT_EQ(j["lines"]["angle_deg"]["count"], 0);
}

TEST_F(EvaluateCli, FrameMissingFromTargetsIsMissedUnlessSkipped) {
    const std::string only0 = "{ \"frame\": 0, \"t_us\": 0, \"status\": \"ok\" }\n";
    ASSERT_EQ(run(only0).status, 0);
    EXPECT_EQ(report()["frames"]["missing_from_targets"], 1);
    EXPECT_EQ(report()["lines"]["false_negatives"], 2);
    ASSERT_EQ(run(only0, {"--skip-missing-frames"}).status, 0);
    EXPECT_EQ(report()["frames"]["scored"], 1);
    EXPECT_EQ(report()["lines"]["false_negatives"], 1);
}

TEST_F(EvaluateCli, TargetsNamingAFrameTheTruthLacksIsAnError) {
    const auto r = run("{ \"frame\": 0, \"t_us\": 0, \"status\": \"ok\" }\n"
                       "{ \"frame\": 9, \"t_us\": 5, \"status\": \"ok\" }\n");
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.err.find("targets line 2: frame 9 is not in"), std::string::npos) << r.err;
}

TEST_F(EvaluateCli, MalformedTargetsLineIsNamed) {
    const auto r = run("{ \"frame\": 0, \"t_us\": 0, \"status\": \"ok\" }\n{ \"frame\": 1, \n");
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.err.find("targets.jsonl:2: not valid JSON"), std::string::npos) << r.err;
}

TEST_F(EvaluateCli, GatesComeFromTheCommandLine) {
    // A 50 mm centre gate lets a prediction 20 mm from the 15 mm fruit match.
    const std::string far =
        R"({ "frame": 0, "t_us": 0, "status": "ok", "fruits": [ { "id": 0, "centre_mm": [50, 30, 820] } ] })"
        "\n";
    ASSERT_EQ(run(far).status, 0);
    EXPECT_EQ(report()["fruits"]["true_positives"], 0);
    ASSERT_EQ(run(far, {"--max-centre-distance-mm", "50"}).status, 0);
    EXPECT_EQ(report()["fruits"]["true_positives"], 1);
    EXPECT_EQ(report()["options"]["max_centre_distance_mm"], 50.0);
    EXPECT_EQ(run(far, {"--max-line-distance-mm", "-3"}).status, 2);
}

TEST(EvaluateCliUsage, HelpStatesTheMatchingRule) {
    const auto help = runCli(runEvaluate, {"--help"});
    EXPECT_EQ(help.status, 0);
    EXPECT_NE(help.out.find("one to one"), std::string::npos);
    EXPECT_NE(help.out.find("Hungarian"), std::string::npos);
    EXPECT_EQ(runCli(runEvaluate, {}).status, 2);
    EXPECT_EQ(runCli(runEvaluate, {"--truth", "x", "--bogus", "1"}).status, 2);
    EXPECT_EQ(runCli(runEvaluate, {"--truth"}).status, 2);
}

TEST(EvaluateCliFiles, MalformedTruthNamesFileAndKey) {
    ReplayFolder folder;
    folder.addFrame(0, R"({ "frame": 0, "objects": [ { "id": 1, "kind": "fruit" } ] })");
    folder.finish();
    folder.writeText("t.jsonl", "{ \"frame\": 0, \"t_us\": 0, \"status\": \"ok\" }\n");
    const auto r = runCli(runEvaluate, {"--truth", folder.dir(), "--targets", folder.path("t.jsonl")});
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.err.find("frames/000000.truth.json: objects[0].centre_mm: missing"),
              std::string::npos)
        << r.err;
}

TEST(EvaluateCliFiles, TruthFrameNumberMustMatchTheManifest) {
    ReplayFolder folder;
    folder.addFrame(0, R"({ "frame": 3, "objects": [] })");
    folder.finish();
    folder.writeText("t.jsonl", "");
    const auto r = runCli(runEvaluate, {"--truth", folder.dir(), "--targets", folder.path("t.jsonl")});
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.err.find("manifest lists it as frame 0"), std::string::npos) << r.err;
}

TEST(EvaluateCliFiles, EmptyTruthAndTargetsGiveUndefinedRatios) {
    ReplayFolder folder;
    folder.addFrame(0, R"({ "frame": 0, "objects": [] })");
    folder.finish();
    folder.writeText("t.jsonl", "{ \"frame\": 0, \"t_us\": 0, \"status\": \"ok\" }\n");
    const auto r = runCli(runEvaluate, {"--truth", folder.dir(), "--targets", folder.path("t.jsonl"),
                                        "--json", folder.path("r.json")});
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json j = readJson(folder.path("r.json"));
    EXPECT_TRUE(j["lines"]["precision"].is_null());
    EXPECT_TRUE(j["lines"]["recall"].is_null());
    EXPECT_TRUE(j["fruits"]["f1"].is_null());
}

TEST(EvaluateCliFiles, SegmentationFromPredictedLabelMaps) {
    ReplayFolder folder;
    // 4x2 maps of segmentation_metrics_test: IoU 3/5, 2/3, 1/2.
    folder.addFrame(0, R"({ "frame": 0, "objects": [] })", {0, 0, 1, 1, 2, 2, 3, 3}, 4, 2);
    folder.addFrame(1, R"({ "frame": 1, "objects": [] })", {0, 0, 0, 0}, 2, 2);
    folder.finish();
    ReplayFolder predicted;  // only frame 0 predicted: frame 1 is left out with a note
    predicted.addFrame(0, "", {0, 1, 1, 1, 2, 0, 0, 3}, 4, 2);
    folder.writeText("t.jsonl", "");
    folder.writeText("profile.json", R"({ "stages": { "segmentation": { "count": 2, "min_us": 1,
        "median_us": 2, "p99_us": 3, "max_us": 4 } },
        "frames": { "captured": 2, "processed": 2, "errors": 0, "dropped": 0 } })");
    const auto r = runCli(runEvaluate, {"--truth", folder.dir(), "--targets", folder.path("t.jsonl"),
                                        "--pred-labels", predicted.dir(), "--profile",
                                        folder.path("profile.json"), "--json", folder.path("r.json")});
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json j = readJson(folder.path("r.json"));
    const auto& s = j["segmentation"];
    ASSERT_TRUE(s.is_object()) << j.dump(2);
    EXPECT_EQ(s["frames"], 1);
    EXPECT_DOUBLE_EQ(s["iou"]["background"].get<double>(), 0.6);
    EXPECT_DOUBLE_EQ(s["iou"]["fruit"].get<double>(), 2.0 / 3.0);
    EXPECT_DOUBLE_EQ(s["iou"]["twig"].get<double>(), 0.5);
    EXPECT_TRUE(s["iou"]["bunch"].is_null());
    EXPECT_DOUBLE_EQ(s["miou_foreground"].get<double>(), (2.0 / 3.0 + 0.5) / 2.0);
    EXPECT_NE(j["segmentation_note"].get<std::string>().find("1 frame(s) without"),
              std::string::npos);
    EXPECT_EQ(j["profile"]["frames"]["captured"], 2);
    EXPECT_NE(r.out.find("mIoU"), std::string::npos);
}

}  // namespace
}  // namespace pickline
