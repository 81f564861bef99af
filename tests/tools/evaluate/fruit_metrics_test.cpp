#include "tools/evaluate/fruit_metrics.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "tests/tools/evaluate/builders.hpp"

namespace pickline {
namespace {

using test::predictedFruit;
using test::trueFruit;
using V = Eigen::Vector3d;

V tilted(double deg) {  // unit vector at `deg` from +z, in the y-z plane
    const double a = deg * std::numbers::pi / 180.0;
    return {0.0, std::sin(a), std::cos(a)};
}

TEST(FruitMetrics, KnownOffsetsGiveKnownMedeAndMedad) {
    TruthFrame t;
    TargetsFrame p;
    const double dx[] = {7.0, -1.0, 3.0, 9.0, 2.0};  // MEDE 3, MEDAD 4 (statistics_test)
    const double dz[] = {13.0, 10.0, 16.0, 13.0, 12.0};  // MEDE 13, |dz - 13| = {0,3,3,0,1}: 1
    for (int i = 0; i < 5; ++i) {
        const V centre(200.0 * i, 0.0, 900.0);
        t.fruits.push_back(trueFruit(i, centre, 30.0));
        const double r = 30.0 + (i % 2 == 0 ? -0.5 : 1.0);  // diameter errors -1, +2, -1, +2, -1
        p.fruits.push_back(predictedFruit(10 + i, centre + V(dx[i], -4.0, dz[i]), r));
    }
    FruitScorer scorer(0.0);
    scorer.addFrame(t, &p);
    const FruitReport r = scorer.report();
    ASSERT_EQ(r.counts.truePositives, 5u);
    EXPECT_DOUBLE_EQ(r.errorX_mm.median, 3.0);
    EXPECT_DOUBLE_EQ(r.errorX_mm.medad, 4.0);
    EXPECT_DOUBLE_EQ(r.errorY_mm.median, -4.0);
    EXPECT_DOUBLE_EQ(r.errorY_mm.medad, 0.0);
    EXPECT_DOUBLE_EQ(r.errorZ_mm.median, 13.0);
    EXPECT_DOUBLE_EQ(r.errorZ_mm.medad, 1.0);
    EXPECT_DOUBLE_EQ(r.diameterError_mm.median, -1.0);
    EXPECT_DOUBLE_EQ(r.diameterError_mm.medad, 0.0);
    EXPECT_EQ(r.diameterError_mm.count, 5u);
    EXPECT_DOUBLE_EQ(r.counts.f1(), 1.0);
}

TEST(FruitMetrics, KnownPoseAnglesGiveMedeAndMad) {
    TruthFrame t;
    TargetsFrame p;
    const double angles[] = {40.0, 10.0, 20.0};  // MEDE 20, MAD median{20, 10, 0} = 10
    for (int i = 0; i < 3; ++i) {
        const V centre(100.0 * i, 0.0, 700.0);
        t.fruits.push_back(trueFruit(i, centre, 20.0, 50, V(0, 0, 1)));
        p.fruits.push_back(predictedFruit(i, centre, std::nullopt, tilted(angles[i]) * 3.0));
    }
    // One more pair without a true pose: matched, but not in the pose figures.
    t.fruits.push_back(trueFruit(9, V(-300, 0, 700), 20.0));
    p.fruits.push_back(predictedFruit(9, V(-300, 0, 700), std::nullopt, V(1, 0, 0)));
    FruitScorer scorer(0.0);
    scorer.addFrame(t, &p);
    const FruitReport r = scorer.report();
    ASSERT_EQ(r.counts.truePositives, 4u);
    EXPECT_EQ(r.poseError_deg.count, 3u);
    EXPECT_NEAR(r.poseError_deg.median, 20.0, 1e-9);
    EXPECT_NEAR(r.poseError_deg.medad, 10.0, 1e-9);
    EXPECT_NEAR(r.poseWithin25, 2.0 / 3.0, 1e-12);
    EXPECT_NEAR(r.poseWithin45, 1.0, 1e-12);
    EXPECT_EQ(r.diameterError_mm.count, 0u);  // no radius predicted
}

// Guava paper Sec. 3.2: no ground-truth pose where the mother branch is invisible. A fruit whose
// branch is listed hidden is matched but its pose not scored; one predicted without a branch
// (branch -1) is scored and counted.
TEST(FruitMetrics, HiddenMotherBranchIsNotScoredAndNoBranchIsCounted) {
    TruthFrame t;
    t.branches.push_back(test::trueBranch(1, V(0, 0, 700), V(100, 0, 700), 100));
    t.branches.push_back(test::trueBranch(2, V(0, 0, 900), V(100, 0, 900), 0));
    TargetsFrame p;
    for (int i = 0; i < 3; ++i) {
        const V centre(150.0 * i, 60.0, 800.0);
        TruthFruit f = trueFruit(i, centre, 30.0, 100, V(0, 0, 1));
        f.branch = i == 2 ? 2 : 1;
        t.fruits.push_back(f);
        PredictedFruit q = predictedFruit(i, centre, 30.0, tilted(10.0 * (i + 1)));
        q.branch = i == 1 ? -1 : 0;
        p.fruits.push_back(q);
    }
    FruitScorer scorer(0.0);
    scorer.addFrame(t, &p);
    const FruitReport r = scorer.report();
    ASSERT_EQ(r.counts.truePositives, 3u);
    EXPECT_EQ(r.poseError_deg.count, 2u);  // fruits 0 and 1; fruit 2's branch is hidden
    EXPECT_NEAR(r.poseError_deg.median, 15.0, 1e-9);
    EXPECT_EQ(r.poseHiddenBranch, 1u);
    EXPECT_EQ(r.matchedWithoutBranch, 1u);
}

TEST(FruitMetrics, GateIsTheTrueRadiusUnlessFixed) {
    TruthFrame t;
    t.fruits.push_back(trueFruit(1, V(0, 0, 800), 15.0));
    TargetsFrame p;
    p.fruits.push_back(predictedFruit(0, V(0, 0, 820)));  // 20 mm off: outside a 15 mm radius
    FruitScorer byRadius(0.0);
    byRadius.addFrame(t, &p);
    EXPECT_EQ(byRadius.report().counts.truePositives, 0u);
    EXPECT_EQ(byRadius.report().counts.falsePositives, 1u);
    FruitScorer fixed(25.0);
    fixed.addFrame(t, &p);
    EXPECT_EQ(fixed.report().counts.truePositives, 1u);
    EXPECT_DOUBLE_EQ(fixed.report().errorZ_mm.median, 20.0);
}

TEST(FruitMetrics, DuplicatesNoTruthAndNoPredictions) {
    TruthFrame t;
    t.fruits.push_back(trueFruit(1, V(0, 0, 800), 20.0));
    t.fruits.push_back(trueFruit(2, V(100, 0, 800), 20.0));
    t.fruits.push_back(trueFruit(3, V(300, 0, 800), 20.0, 0));  // hidden
    TargetsFrame p;
    p.fruits.push_back(predictedFruit(0, V(2, 0, 800)));
    p.fruits.push_back(predictedFruit(1, V(-3, 0, 800)));   // duplicate of 1
    p.fruits.push_back(predictedFruit(2, V(300, 5, 800)));  // the hidden one: ignored
    FruitScorer scorer(0.0);
    scorer.addFrame(t, &p);
    TargetsFrame none;
    scorer.addFrame(TruthFrame{}, &none);  // a frame with neither adds nothing
    const FruitReport r = scorer.report();
    EXPECT_EQ(r.counts.expected, 2u);
    EXPECT_EQ(r.counts.predictions, 3u);
    EXPECT_EQ(r.counts.truePositives, 1u);
    EXPECT_EQ(r.counts.falsePositives, 1u);
    EXPECT_EQ(r.counts.duplicates, 1u);
    EXPECT_EQ(r.counts.ignored, 1u);
    EXPECT_EQ(r.counts.falseNegatives, 1u);
    EXPECT_DOUBLE_EQ(r.counts.precision(), 0.5);
    EXPECT_DOUBLE_EQ(r.counts.recall(), 0.5);
    EXPECT_DOUBLE_EQ(r.errorX_mm.median, 2.0);

    FruitScorer empty(0.0);
    empty.addFrame(TruthFrame{}, &none);
    EXPECT_TRUE(std::isnan(empty.report().counts.precision()));
    EXPECT_TRUE(std::isnan(empty.report().counts.recall()));
    EXPECT_TRUE(std::isnan(empty.report().errorX_mm.median));
}

}  // namespace
}  // namespace pickline
