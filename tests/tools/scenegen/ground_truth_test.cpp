// Truth lines of branches seen through small gaps: a branch of which a single centreline sample is
// visible still gets a line with two distinct ends (the evaluator refuses zero-length lines).
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include "tools/scenegen/ground_truth.hpp"

namespace pickline::scenegen {
namespace {

constexpr int kSize = 100;

// A vertical 20 mm twig at 500 mm, centreline samples 1 mm apart; at fx = 1000 each sample has
// its own colour pixel row, v = 2 y + 50.
struct OneTwig {
    Scene scene;
    CameraModel colour;
    Pose identity;
    std::vector<std::uint16_t> instances = std::vector<std::uint16_t>(kSize * kSize, 0);

    OneTwig() {
        colour.intrinsics = {.width = kSize, .height = kSize, .fx = 1000.0, .fy = 1000.0, .cx = 50.0, .cy = 50.0};
        SceneObject twig;
        twig.id = 1;
        twig.kind = ObjectKind::kBranch;
        twig.fruitBearing = true;
        twig.centreline = {{0.0, -10.0, 500.0}, {0.0, 10.0, 500.0}};
        twig.radius_mm = {1.0, 1.0};
        scene.objects.push_back(twig);
    }
    void show(int u, int v) { instances[static_cast<std::size_t>(v * kSize + u)] = 1; }
    Line3 line() { return computeTruth(0, scene, colour, identity, instances).objects.at(0).line; }
};

double length(const Line3& l) { return norm(l.p1_mm - l.p0_mm); }

TEST(GroundTruth, OneVisibleSampleGivesALineWithLength) {
    OneTwig t;
    t.show(50, 50);  // the sample at y = 0 only
    const FrameTruth truth = computeTruth(0, t.scene, t.colour, t.identity, t.instances);
    ASSERT_EQ(truth.objects.at(0).visibleCentreline.size(), 1u);
    const Line3 l = truth.objects.at(0).line;
    EXPECT_GT(length(l), kMinTruthLine_mm);
    // The centreline piece around the sample: y from -1 to 1, on the twig.
    EXPECT_NEAR(l.p0_mm.y, -1.0, 1e-6);
    EXPECT_NEAR(l.p1_mm.y, 1.0, 1e-6);
    EXPECT_NEAR(l.p0_mm.x, 0.0, 1e-6);
    EXPECT_NEAR(l.p0_mm.z, 500.0, 1e-6);
}

TEST(GroundTruth, SeveralVisibleSamplesKeepTheirOwnExtent) {
    OneTwig t;
    for (int v = 40; v <= 60; ++v) t.show(50, v);  // samples y = -5 .. 5
    const Line3 l = t.line();
    EXPECT_NEAR(l.p0_mm.y, -5.0, 1e-6);
    EXPECT_NEAR(l.p1_mm.y, 5.0, 1e-6);
}

TEST(GroundTruth, CoincidentVisibleSamplesWidenToTheirNeighbours) {
    // A centreline with a repeated point: two visible samples at the same place.
    std::vector<Vec3> samples = {{0.0, -2.0, 500.0}, {0.0, -1.0, 500.0}, {0.0, 0.0, 500.0},
                                 {0.0, 0.0, 500.0},  {0.0, 1.0, 500.0},  {0.0, 2.0, 500.0}};
    const std::vector<Vec3> visible = {samples[2], samples[3]};
    const Line3 l = visibleLine(visible, samples, 2, 3);
    EXPECT_NEAR(l.p0_mm.y, -1.0, 1e-6);
    EXPECT_NEAR(l.p1_mm.y, 1.0, 1e-6);
}

TEST(GroundTruth, HiddenBranchTakesItsWholeCentreline) {
    OneTwig t;
    const Line3 l = t.line();
    EXPECT_NEAR(length(l), 20.0, 1e-6);
}

}  // namespace
}  // namespace pickline::scenegen
