#include "tools/evaluate/line_metrics.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "tests/tools/evaluate/builders.hpp"

namespace pickline {
namespace {

using test::predictedLine;
using test::trueBranch;
using V = Eigen::Vector3d;

// A fruit-bearing branch 100 mm long along x at 800 mm depth, picking point at its middle.
TruthFrame oneBranch() {
    TruthFrame t;
    t.frame = 0;
    t.branches.push_back(trueBranch(1, V(0, 0, 800), V(100, 0, 800), 500, true, V(50, 0, 800)));
    return t;
}

TEST(LineMetrics, ExactMatchHasNoError) {
    TargetsFrame p;
    p.lines.push_back(predictedLine(0, V(100, 0, 800), V(0, 0, 800), V(50, 0, 800)));
    LineScorer scorer(40.0);
    scorer.addFrame(oneBranch(), &p);
    const LineReport r = scorer.report();
    EXPECT_EQ(r.counts.truePositives, 1u);
    EXPECT_EQ(r.counts.falsePositives, 0u);
    EXPECT_EQ(r.counts.falseNegatives, 0u);
    EXPECT_DOUBLE_EQ(r.counts.precision(), 1.0);
    EXPECT_DOUBLE_EQ(r.counts.recall(), 1.0);
    EXPECT_DOUBLE_EQ(r.counts.f1(), 1.0);
    EXPECT_NEAR(r.angle_deg.median, 0.0, 1e-9);
    EXPECT_DOUBLE_EQ(r.distance_mm.median, 0.0);
    EXPECT_DOUBLE_EQ(r.pickingPointError_mm.median, 0.0);
}

TEST(LineMetrics, KnownRotationGivesThatAngle) {
    // Rotated by 20 degrees about the truth's midpoint, in the x-z plane.
    const double a = 20.0 * std::numbers::pi / 180.0;
    const V mid(50, 0, 800), half(50.0 * std::cos(a), 0.0, 50.0 * std::sin(a));
    TargetsFrame p;
    p.lines.push_back(predictedLine(0, mid - half, mid + half, V(50, 3, 804)));
    LineScorer scorer(40.0);
    scorer.addFrame(oneBranch(), &p);
    const LineReport r = scorer.report();
    ASSERT_EQ(r.counts.truePositives, 1u);
    EXPECT_NEAR(r.angle_deg.median, 20.0, 1e-9);
    EXPECT_DOUBLE_EQ(r.angle_deg.std, 0.0);
    EXPECT_NEAR(r.pickingPointError_mm.median, 5.0, 1e-12);
}

TEST(LineMetrics, AngleMedianAndStdOverSeveralFrames) {
    LineScorer scorer(40.0);
    const double angles[] = {10.0, 20.0, 60.0};
    for (double deg : angles) {
        const double a = deg * std::numbers::pi / 180.0;
        const V mid(50, 0, 800), half(20.0 * std::cos(a), 20.0 * std::sin(a), 0.0);
        TargetsFrame p;
        p.lines.push_back(predictedLine(0, mid - half, mid + half));
        scorer.addFrame(oneBranch(), &p);
    }
    const LineReport r = scorer.report();
    ASSERT_EQ(r.counts.truePositives, 3u);
    EXPECT_NEAR(r.angle_deg.median, 20.0, 1e-9);
    // Population std of {10, 20, 60}: mean 30, variance (400 + 100 + 900) / 3.
    EXPECT_NEAR(r.angle_deg.std, std::sqrt(1400.0 / 3.0), 1e-9);
    EXPECT_EQ(r.pickingPointError_mm.count, 0u);  // no picking points predicted
}

TEST(LineMetrics, FarLineIsUnmatched) {
    TargetsFrame p;
    p.lines.push_back(predictedLine(0, V(0, 50, 800), V(100, 50, 800)));  // 50 mm > 40 mm gate
    LineScorer scorer(40.0);
    scorer.addFrame(oneBranch(), &p);
    const LineReport r = scorer.report();
    EXPECT_EQ(r.counts.truePositives, 0u);
    EXPECT_EQ(r.counts.falsePositives, 1u);
    EXPECT_EQ(r.counts.falseNegatives, 1u);
    EXPECT_DOUBLE_EQ(r.counts.precision(), 0.0);
    EXPECT_DOUBLE_EQ(r.counts.recall(), 0.0);
    EXPECT_DOUBLE_EQ(r.counts.f1(), 0.0);
    EXPECT_EQ(r.angle_deg.count, 0u);
    // The same line inside a wider gate matches.
    LineScorer wide(60.0);
    wide.addFrame(oneBranch(), &p);
    EXPECT_EQ(wide.report().counts.truePositives, 1u);
}

TEST(LineMetrics, DuplicateIsOneMatchAndOneFalsePositive) {
    TargetsFrame p;
    p.lines.push_back(predictedLine(0, V(0, 5, 800), V(100, 5, 800)));
    p.lines.push_back(predictedLine(1, V(0, 1, 800), V(100, 1, 800)));
    LineScorer scorer(40.0);
    scorer.addFrame(oneBranch(), &p);
    const LineReport r = scorer.report();
    EXPECT_EQ(r.counts.truePositives, 1u);
    EXPECT_EQ(r.counts.falsePositives, 1u);
    EXPECT_EQ(r.counts.duplicates, 1u);
    EXPECT_DOUBLE_EQ(r.counts.precision(), 0.5);
    EXPECT_DOUBLE_EQ(r.counts.recall(), 1.0);
    ASSERT_EQ(r.matches.size(), 1u);
    EXPECT_EQ(r.matches[0].predictionId, 1);  // the nearer one
    EXPECT_DOUBLE_EQ(r.matches[0].distance_mm, 1.0);
}

TEST(LineMetrics, NoPredictionsGiveZeroRecallAndUndefinedPrecision) {
    TargetsFrame p;
    LineScorer scorer(40.0);
    scorer.addFrame(oneBranch(), &p);
    const LineReport r = scorer.report();
    EXPECT_EQ(r.counts.falseNegatives, 1u);
    EXPECT_DOUBLE_EQ(r.counts.recall(), 0.0);
    EXPECT_TRUE(std::isnan(r.counts.precision()));
    EXPECT_TRUE(std::isnan(r.counts.f1()));
    EXPECT_DOUBLE_EQ(r.litchiPaperPrecision(), 0.0);
}

TEST(LineMetrics, NoTruthGivesUndefinedRecallAndZeroPrecision) {
    TruthFrame t;
    TargetsFrame p;
    p.lines.push_back(predictedLine(0, V(0, 0, 800), V(100, 0, 800)));
    LineScorer scorer(40.0);
    scorer.addFrame(t, &p);
    const LineReport r = scorer.report();
    EXPECT_EQ(r.counts.falsePositives, 1u);
    EXPECT_DOUBLE_EQ(r.counts.precision(), 0.0);
    EXPECT_TRUE(std::isnan(r.counts.recall()));
    EXPECT_TRUE(std::isnan(r.litchiPaperPrecision()));
}

TEST(LineMetrics, HiddenTruthIsNotExpectedAndItsDetectionIsIgnored) {
    TruthFrame t = oneBranch();
    t.branches.push_back(trueBranch(2, V(0, 200, 800), V(100, 200, 800), 0));  // hidden
    TargetsFrame p;
    p.lines.push_back(predictedLine(0, V(0, 0, 800), V(100, 0, 800)));
    p.lines.push_back(predictedLine(1, V(0, 202, 800), V(100, 202, 800)));
    LineScorer scorer(40.0);
    scorer.addFrame(t, &p);
    const LineReport r = scorer.report();
    EXPECT_EQ(r.counts.expected, 1u);
    EXPECT_EQ(r.counts.truePositives, 1u);
    EXPECT_EQ(r.counts.ignored, 1u);
    EXPECT_EQ(r.counts.falsePositives, 0u);
    EXPECT_DOUBLE_EQ(r.counts.precision(), 1.0);
}

TEST(LineMetrics, LineOnAFruitlessBranchIsAFalsePositive) {
    TruthFrame t = oneBranch();
    t.branches.push_back(trueBranch(3, V(0, 300, 800), V(100, 300, 800), 400, false));
    TargetsFrame p;
    p.lines.push_back(predictedLine(0, V(0, 300, 800), V(100, 300, 800)));
    LineScorer scorer(40.0);
    scorer.addFrame(t, &p);
    const LineReport r = scorer.report();
    EXPECT_EQ(r.counts.expected, 1u);
    EXPECT_EQ(r.counts.falsePositives, 1u);
    EXPECT_EQ(r.onFruitless, 1u);
    EXPECT_EQ(r.counts.falseNegatives, 1u);
}

TEST(LineMetrics, MissingFrameCountsItsTruthAsMissed) {
    LineScorer scorer(40.0);
    scorer.addFrame(oneBranch(), nullptr);
    const LineReport r = scorer.report();
    EXPECT_EQ(r.counts.falseNegatives, 1u);
    EXPECT_EQ(r.counts.predictions, 0u);
}

TEST(LineMetrics, OneToOneBeatsGreedyNearest) {
    // Prediction 0 is nearest truth A but also near truth B; prediction 1 only near A.
    TruthFrame t;
    t.branches.push_back(trueBranch(10, V(0, 0, 800), V(100, 0, 800)));   // A
    t.branches.push_back(trueBranch(11, V(0, 30, 800), V(100, 30, 800))); // B
    TargetsFrame p;
    p.lines.push_back(predictedLine(0, V(0, 10, 800), V(100, 10, 800)));   // A 10, B 20
    p.lines.push_back(predictedLine(1, V(0, -15, 800), V(100, -15, 800))); // A 15, B 45 refused
    LineScorer scorer(40.0);
    scorer.addFrame(t, &p);
    const LineReport r = scorer.report();
    EXPECT_EQ(r.counts.truePositives, 2u);
    ASSERT_EQ(r.matches.size(), 2u);
    EXPECT_EQ(r.matches[0].truthId, 11);
    EXPECT_EQ(r.matches[1].truthId, 10);
}

}  // namespace
}  // namespace pickline
