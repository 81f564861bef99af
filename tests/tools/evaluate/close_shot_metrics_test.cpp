// The close-shot success rule on hand-made truth and targets: one case per category of the litchi
// long/close paper's Fig. 18, the choice of the shot's bunch and main fork, and the report.
#include "tools/evaluate/close_shot_metrics.hpp"

#include <cmath>
#include <fstream>
#include <numbers>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/tools/evaluate/builders.hpp"
#include "tools/evaluate/evaluate_cli.hpp"
#include "tests/tools/evaluate/replay_folder.hpp"

namespace pickline {
namespace {

using test::predictedLine;
using test::trueBranch;
using V = Eigen::Vector3d;

TruthBunch bunch(std::int64_t id, V lo, V hi, std::int64_t fruit) {
    TruthBunch b;
    b.id = id;
    b.boxMin_mm = lo;
    b.boxMax_mm = hi;
    b.fruits = {fruit};
    return b;
}

TruthStemBifurcation fork(std::int64_t id, V centre, std::int64_t bunchId) {
    TruthStemBifurcation s;
    s.id = id;
    s.centre_mm = centre;
    s.bunch = bunchId;
    return s;
}

// The shot's bunch 20 hangs from stem 1, visible from y = -50 down to its main fork at y = -10,
// 140 mm away; a neighbour bunch 40 on stem 41 is 150 mm to the right.
TruthFrame shot() {
    TruthFrame t;
    t.frame = 0;
    t.branches.push_back(trueBranch(1, V(0, -50, 140), V(0, -10, 140), 900, true, V(0, -30, 140)));
    t.branches.back().fruits = {7};
    t.branches.push_back(trueBranch(41, V(150, -50, 160), V(150, -10, 160), 700, true));
    t.branches.back().fruits = {47};
    t.fruits.push_back(test::trueFruit(7, V(0, 20, 130), 15.0));
    t.fruits.push_back(test::trueFruit(47, V(150, 20, 160), 15.0));
    t.bunches.push_back(bunch(40, V(120, 0, 140), V(180, 60, 200), 47));
    t.bunches.push_back(bunch(20, V(-30, 0, 100), V(30, 60, 160), 7));
    t.stemBifurcations.push_back(fork(31, V(5, 5, 138), 20));   // a lower fork, listed first
    t.stemBifurcations.push_back(fork(30, V(0, -10, 140), 20));  // the main fork: uppermost
    t.stemBifurcations.push_back(fork(50, V(150, -30, 160), 40));
    return t;
}

TargetsFrame lines(std::initializer_list<PredictedLine> l) {
    TargetsFrame p;
    p.lines = l;
    return p;
}

CloseShotResult scoreOne(const TargetsFrame* p, CloseShotOptions o = {}) {
    CloseShotScorer scorer(o);
    scorer.addFrame(shot(), p);
    const CloseShotReport r = scorer.report();
    EXPECT_EQ(r.scored, 1u);
    return r.results.at(0);
}

TEST(CloseShot, CorrectLineOnTheStem) {
    const TargetsFrame p = lines({predictedLine(0, V(0, -48, 141), V(0, -12, 139))});
    const CloseShotResult r = scoreOne(&p);
    EXPECT_EQ(r.category, CloseShotCategory::kCorrect);
    EXPECT_EQ(r.bunchId, 20);
    EXPECT_EQ(r.stemId, 1);
    ASSERT_TRUE(r.mainForkId.has_value());
    EXPECT_EQ(*r.mainForkId, 30);
    EXPECT_NEAR(*r.pickDistance_mm, 1.0, 1e-9);  // p0 is the picking point without one given
    EXPECT_NEAR(*r.coverage, 0.9, 1e-9);
    EXPECT_NEAR(*r.overhang_mm, 0.0, 1e-9);
    EXPECT_LT(*r.angle_deg, 3.2);
    EXPECT_TRUE(closeShotSuccess(r.category));
}

TEST(CloseShot, TooShortAndTooLongAreSuccesses) {
    const TargetsFrame shortLine = lines({predictedLine(0, V(0, -30, 140), V(0, -20, 140))});
    CloseShotResult r = scoreOne(&shortLine);
    EXPECT_EQ(r.category, CloseShotCategory::kTooLongOrShort);
    EXPECT_NEAR(*r.coverage, 0.25, 1e-9);
    EXPECT_TRUE(closeShotSuccess(r.category));
    // Past the main fork into the bifurcate stems by 15 mm; the picking point stays on the stem.
    const TargetsFrame longLine = lines({predictedLine(0, V(0, -45, 140), V(0, 5, 140))});
    r = scoreOne(&longLine);
    EXPECT_EQ(r.category, CloseShotCategory::kTooLongOrShort);
    EXPECT_NEAR(*r.overhang_mm, 15.0, 1e-9);
    // The same line is correct when 15 mm of overhang is allowed.
    CloseShotOptions lenient;
    lenient.maxOverhang_mm = 20.0;
    EXPECT_EQ(scoreOne(&longLine, lenient).category, CloseShotCategory::kCorrect);
}

TEST(CloseShot, PiecesOfTheStemAreIntermittent) {
    const TargetsFrame p = lines({predictedLine(0, V(0, -48, 140), V(0, -35, 140)),
                                  predictedLine(1, V(1, -28, 140), V(1, -12, 140))});
    const CloseShotResult r = scoreOne(&p);
    EXPECT_EQ(r.category, CloseShotCategory::kIntermittent);
    EXPECT_TRUE(closeShotSuccess(r.category));
    // A second line elsewhere (on the neighbour) does not make the stem intermittent.
    const TargetsFrame q = lines({predictedLine(0, V(0, -48, 140), V(0, -35, 140)),
                                  predictedLine(1, V(150, -45, 160), V(150, -15, 160))});
    EXPECT_EQ(scoreOne(&q).category, CloseShotCategory::kTooLongOrShort);
}

TEST(CloseShot, OffsetLinesAreFailures) {
    // On the neighbour's stem.
    const TargetsFrame neighbour = lines({predictedLine(0, V(150, -48, 160), V(150, -12, 160))});
    CloseShotResult r = scoreOne(&neighbour);
    EXPECT_EQ(r.category, CloseShotCategory::kOffset);
    EXPECT_FALSE(closeShotSuccess(r.category));
    // Parallel, 12 mm to the side: the picking point misses by more than 10 mm.
    const TargetsFrame beside = lines({predictedLine(0, V(12, -48, 140), V(12, -12, 140))});
    r = scoreOne(&beside);
    EXPECT_EQ(r.category, CloseShotCategory::kOffset);
    EXPECT_NEAR(*r.pickDistance_mm, 12.0, 1e-9);
    // Through the picking point but turned 40 degrees in the image plane.
    const double a = 40.0 * std::numbers::pi / 180.0;
    const V pick(0, -40, 140), along(15.0 * std::sin(a), 15.0 * std::cos(a), 0.0);
    const TargetsFrame turned = lines({predictedLine(0, pick, pick + along)});
    r = scoreOne(&turned);
    EXPECT_EQ(r.category, CloseShotCategory::kOffset);
    EXPECT_NEAR(*r.angle_deg, 40.0, 1e-9);
    CloseShotOptions wide;
    wide.maxAngle_deg = 45.0;
    EXPECT_NE(scoreOne(&turned, wide).category, CloseShotCategory::kOffset);
    // An explicit picking point is used instead of p0.
    TargetsFrame offPick = lines({predictedLine(0, V(0, -48, 140), V(0, -12, 140), V(0, -30, 160))});
    EXPECT_EQ(scoreOne(&offPick).category, CloseShotCategory::kOffset);
}

TEST(CloseShot, NoLineIsNotFound) {
    const TargetsFrame empty;
    EXPECT_EQ(scoreOne(&empty).category, CloseShotCategory::kNotFound);
    const CloseShotResult failed = scoreOne(nullptr);
    EXPECT_EQ(failed.category, CloseShotCategory::kNotFound);
    EXPECT_FALSE(failed.angle_deg.has_value());
    EXPECT_FALSE(closeShotSuccess(failed.category));
}

TEST(CloseShot, ReportCountsCategoriesRateAndMedians) {
    CloseShotScorer scorer{CloseShotOptions{}};
    const TargetsFrame correct = lines({predictedLine(0, V(0, -48, 140), V(0, -12, 140))});
    const TargetsFrame shortLine = lines({predictedLine(0, V(2, -30, 140), V(2, -20, 140))});
    const TargetsFrame offset = lines({predictedLine(0, V(150, -48, 160), V(150, -12, 160))});
    scorer.addFrame(shot(), &correct);
    scorer.addFrame(shot(), &shortLine);
    scorer.addFrame(shot(), &offset);
    scorer.addFrame(shot(), nullptr);
    TruthFrame noBunch;
    scorer.addFrame(noBunch, &correct);
    const CloseShotReport r = scorer.report();
    EXPECT_EQ(r.scored, 4u);
    EXPECT_EQ(r.withoutStem, 1u);
    EXPECT_EQ(r.successes, 2u);
    EXPECT_DOUBLE_EQ(r.successRate(), 0.5);
    EXPECT_EQ(r.count(CloseShotCategory::kCorrect), 1u);
    EXPECT_EQ(r.count(CloseShotCategory::kTooLongOrShort), 1u);
    EXPECT_EQ(r.count(CloseShotCategory::kOffset), 1u);
    EXPECT_EQ(r.count(CloseShotCategory::kNotFound), 1u);
    EXPECT_EQ(r.pickDistance_mm.count, 3u);  // frames with a line
    EXPECT_NEAR(r.pickDistance_mm.median, 2.0, 1e-9);  // {0, 2, 150.x}
    EXPECT_TRUE(std::isnan(CloseShotScorer(CloseShotOptions{}).report().successRate()));
}

constexpr const char* kCloseTruth = R"({ "frame": 0, "objects": [
  { "id": 1, "kind": "branch", "fruit_bearing": true,
    "line": { "p0_mm": [0, -50, 140], "p1_mm": [0, -10, 140] }, "picking_point_mm": [0, -30, 140],
    "visible_px": 900, "fruits": [2] },
  { "id": 2, "kind": "fruit", "centre_mm": [0, 20, 130], "radius_mm": 15, "branch": 1,
    "pose": [0, 1, 0], "visible_px": 5000 },
  { "id": 3, "kind": "bunch", "box_min_mm": [-30, 0, 100], "box_max_mm": [30, 60, 160], "fruits": [2],
    "approach_mm": [0, 0, 0] },
  { "id": 4, "kind": "stem_bifurcation", "centre_mm": [0, -10, 140], "bunch": 3 } ] })";

TEST(CloseShot, EvaluatorScoresCloseFoldersOnly) {
    for (const char* view : {"close", "canopy"}) {
        test::ReplayFolder folder;
        folder.manifest.view = view;
        folder.addFrame(0, kCloseTruth);
        std::string second = kCloseTruth;
        second.replace(second.find("\"frame\": 0"), 10, "\"frame\": 1");
        folder.addFrame(1, second);
        folder.finish();
        folder.writeText("t.jsonl",
                         R"({ "frame": 0, "t_us": 0, "status": "ok", "lines": [ { "id": 0, "p0_mm": [0, -47, 140],)"
                         R"( "p1_mm": [0, -13, 140], "picking_point_mm": [0, -47, 140] } ] })"
                         "\n"
                         R"({ "frame": 1, "t_us": 1, "status": "ok", "lines": [] })"
                         "\n");
        const test::CliResult r = test::runCli(runEvaluate, {"--truth", folder.dir(), "--targets", folder.path("t.jsonl"),
                                                             "--close-max-angle-deg", "20", "--json", folder.path("r.json")});
        ASSERT_EQ(r.status, 0) << r.err;
        std::ifstream in(folder.path("r.json"));
        const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
        ASSERT_FALSE(j.is_discarded());
        if (std::string(view) == "close") {
            const nlohmann::json& c = j["close_shot"];
            EXPECT_EQ(c["max_angle_deg"], 20.0);
            EXPECT_EQ(c["scored"], 2);
            EXPECT_EQ(c["success_rate"], 0.5);
            EXPECT_EQ(c["categories"]["correct"], 1);
            EXPECT_EQ(c["categories"]["not_found"], 1);
            EXPECT_EQ(c["frames"][0]["main_fork"], 4);
            EXPECT_EQ(c["frames"][0]["stem"], 1);
            EXPECT_EQ(c["frames"][1]["category"], "not_found");
            EXPECT_TRUE(c["frames"][1]["angle_deg"].is_null());
            EXPECT_NE(r.out.find("close shot  (litchi long/close Sec. 3.3.3: pick within 10.0 mm of the true stem, "
                                 "angle within 20.0 deg"), std::string::npos) << r.out;
            EXPECT_NE(r.out.find("frames 2  success 1  success rate 0.5000"), std::string::npos) << r.out;
            EXPECT_NE(r.out.find("correct 1  too long or short 0  intermittent 0  | offset 0  not found 1"),
                      std::string::npos) << r.out;
        } else {
            EXPECT_TRUE(j["close_shot"].is_null());
            EXPECT_EQ(r.out.find("close shot"), std::string::npos) << r.out;
        }
    }
    const test::CliResult bad = test::runCli(runEvaluate, {"--truth", "x", "--targets", "y", "--close-min-coverage", "1.5"});
    EXPECT_EQ(bad.status, 2);
    EXPECT_NE(bad.err.find("--close-min-coverage: '1.5' is not a share in (0, 1]"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace pickline
