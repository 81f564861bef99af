#include "algorithms/registration/skeleton_points.hpp"

#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "algorithms/core/labels.hpp"
#include "algorithms/registration/depth_registration.hpp"
#include "tests/algorithms/registration/twin_cameras.hpp"
#include "tests/support/alloc_guard.hpp"

namespace pickline::registration {
namespace {

// Depth 64x48; colour twice as fine with the same field of view and no baseline; grid scale 2, so
// grid cell (x, y) holds depth pixel (x, y) and is colour pixels 2x..2x+1, 2y..2y+1.
using namespace twin;  // NOLINT(google-build-using-namespace): the tests' camera pair

// The colour-frame point of grid cell (x, y) at depth z (cell centre 2x + 0.5, 2y + 0.5).
double rayX(int x) { return (2.0 * x + 0.5 - 63.5) / 120.0; }
double rayY(int y) { return (2.0 * y + 0.5 - 47.5) / 120.0; }

struct SkeletonPointsFixture {
    Arena arena = std::move(*Arena::create(16u << 20));
    DepthRegistration depthReg;
    ColourGridRegistration grid;
    SkeletonPoints points;
    PointCloud cloud;
    SkeletonPointsParams params;
    std::vector<std::uint16_t> depth = std::vector<std::uint16_t>(kDw * kDh, 0);
    std::vector<std::uint8_t> labels = std::vector<std::uint8_t>(kCw * kCh, kLabelBackground);
    std::vector<std::uint8_t> skeleton = std::vector<std::uint8_t>(kDw * kDh, 0);

    Status configure() {
        PICKLINE_TRY(depthReg.configure({}, depthCamera(), colourCamera(), RigidTransform::identity(), arena));
        ColourGridParams g;
        g.scale = 2;
        PICKLINE_TRY(grid.configure(g, depthCamera(), colourCamera(), RigidTransform::identity(), arena));
        auto c = PointCloud::create(arena, 4096, "test.cloud");
        if (!c) return std::unexpected(c.error());
        cloud = *c;
        return points.configure(params, colourCamera(), 2, RigidTransform::identity(), kDw, kDh, arena);
    }
    // A twig cell: its colour pixels labelled twig and the skeleton set.
    void twig(int x, int y) {
        for (int dy = 0; dy < 2; ++dy) {
            for (int dx = 0; dx < 2; ++dx) labels[static_cast<std::size_t>((2 * y + dy) * kCw + 2 * x + dx)] = kLabelTwig;
        }
        skeleton[static_cast<std::size_t>(y * kDw + x)] = 1;
    }
    void seed(int x, int y, int z) { depth[static_cast<std::size_t>(y * kDw + x)] = static_cast<std::uint16_t>(z); }
    Expected<SkeletonPointsStats> run() {
        auto l = ConstLabelView::packed(labels.data(), kCw, kCh);
        auto r = depthReg.process(ConstDepthView::packed(depth.data(), kDw, kDh), l);
        if (!r) return std::unexpected(r.error());
        auto g = grid.process(l, depthReg.xyz());
        if (!g) return std::unexpected(g.error());
        return points.process(ConstLabelView::packed(skeleton.data(), kDw, kDh), grid, depthReg.xyz(), cloud);
    }
};

// A straight twig along row 20 from x = 5 to 55 whose depth rises 4 mm per cell, measured at
// three cells only: every cell gets its depth on the line through them.
TEST(SkeletonPoints, CarriesDepthAlongTheTwigBetweenAndBeyondTheSamples) {
    SkeletonPointsFixture f;
    f.params.spacing_mm = 0.0f;  // one point per cell
    ASSERT_TRUE(f.configure());
    for (int x = 5; x <= 55; ++x) f.twig(x, 20);
    for (int x : {20, 30, 40}) f.seed(x, 20, 600 + 4 * x);
    auto s = f.run();
    ASSERT_TRUE(s) << s.error().message();
    EXPECT_EQ(s->regions, 1u);
    EXPECT_EQ(s->maskPixels, 51u);
    EXPECT_EQ(s->seeds, 3u);
    ASSERT_EQ(s->added, 51u);
    ASSERT_EQ(f.cloud.size(), 51u);
    for (std::size_t i = 0; i < f.cloud.size(); ++i) {
        const std::uint32_t cell = f.cloud.pixel()[i];
        const int x = static_cast<int>(cell % kDw);
        ASSERT_EQ(static_cast<int>(cell / kDw), 20);
        const double z = 600.0 + 4.0 * x;
        EXPECT_NEAR(f.cloud.z()[i], z, 1e-3) << "cell x " << x;
        EXPECT_NEAR(f.cloud.x()[i], rayX(x) * z, 1e-3);
        EXPECT_NEAR(f.cloud.y()[i], rayY(20) * z, 1e-3);
    }
}

TEST(SkeletonPoints, DropsASeedOnWhatLiesBehindTheTwig) {
    SkeletonPointsFixture f;
    f.params.spacing_mm = 0.0f;
    ASSERT_TRUE(f.configure());
    for (int x = 5; x <= 55; ++x) f.twig(x, 20);
    for (int x : {10, 20, 30, 40, 50}) f.seed(x, 20, 800);
    f.seed(35, 20, 900);  // a leaf 100 mm behind
    auto s = f.run();
    ASSERT_TRUE(s) << s.error().message();
    EXPECT_EQ(s->seeds, 6u);
    EXPECT_EQ(s->seedsDropped, 1u);
    for (std::size_t i = 0; i < f.cloud.size(); ++i) EXPECT_NEAR(f.cloud.z()[i], 800.0, 1e-3);
}

TEST(SkeletonPoints, FewSeedsGiveAFlatDepthAndNoSeedNoPoints) {
    SkeletonPointsFixture f;
    f.params.spacing_mm = 0.0f;
    f.params.fruitRadius = 0;
    ASSERT_TRUE(f.configure());
    for (int x = 5; x <= 25; ++x) f.twig(x, 10);  // one seed: flat
    f.seed(12, 10, 700);
    for (int x = 5; x <= 25; ++x) f.twig(x, 30);  // no seed
    auto s = f.run();
    ASSERT_TRUE(s) << s.error().message();
    EXPECT_EQ(s->regions, 2u);
    EXPECT_EQ(s->regionsNoDepth, 1u);
    ASSERT_EQ(s->added, 21u);
    for (std::size_t i = 0; i < f.cloud.size(); ++i) {
        EXPECT_EQ(f.cloud.pixel()[i] / kDw, 10u);
        EXPECT_NEAR(f.cloud.z()[i], 700.0, 1e-3);
    }
}

// A twig with no depth on it, ending on a fruit the camera measures: its depth comes from the
// fruit samples near its cells, and only when the twig itself has none.
TEST(SkeletonPoints, ATwigWithoutDepthTakesItFromTheFruitItBears) {
    SkeletonPointsFixture f;
    f.params.spacing_mm = 0.0f;
    ASSERT_TRUE(f.configure());
    for (int x = 5; x <= 25; ++x) f.twig(x, 20);
    for (int y = 21; y <= 26; ++y) {  // fruit just below the twig's right end
        for (int x = 22; x <= 28; ++x) {
            for (int dy = 0; dy < 2; ++dy) {
                for (int dx = 0; dx < 2; ++dx) f.labels[static_cast<std::size_t>((2 * y + dy) * kCw + 2 * x + dx)] = kLabelFruit;
            }
            f.seed(x, y, 830);
        }
    }
    f.seed(27, 15, 1000);  // background off the fruit and the twig: never a seed
    auto s = f.run();
    ASSERT_TRUE(s) << s.error().message();
    EXPECT_EQ(s->regionsFruitDepth, 1u);
    EXPECT_EQ(s->regionsNoDepth, 0u);
    ASSERT_EQ(s->added, 21u);
    for (std::size_t i = 0; i < f.cloud.size(); ++i) EXPECT_NEAR(f.cloud.z()[i], 830.0, 1e-3);
    // With a twig sample the fruit is not used.
    f.seed(10, 20, 800);
    auto t = f.run();
    ASSERT_TRUE(t);
    EXPECT_EQ(t->regionsFruitDepth, 0u);
    for (std::size_t i = 0; i < f.cloud.size(); ++i) EXPECT_NEAR(f.cloud.z()[i], 800.0, 1e-3);
}

TEST(SkeletonPoints, SpacingThinsThePointsEvenlyInMillimetres) {
    SkeletonPointsFixture f;
    f.params.spacing_mm = 20.0f;
    ASSERT_TRUE(f.configure());
    for (int x = 5; x <= 55; ++x) f.twig(x, 20);
    for (int x : {10, 30, 50}) f.seed(x, 20, 720);
    // A cell is 2 colour pixels = 720 / 60 = 12 mm at 720 mm: 50 hops = 600 mm of path, so one
    // point per 20 mm stretch, 31 in all.
    auto s = f.run();
    ASSERT_TRUE(s) << s.error().message();
    EXPECT_EQ(s->added, 31u);
    for (std::size_t i = 1; i < f.cloud.size(); ++i) {
        const double dx = f.cloud.x()[i] - f.cloud.x()[i - 1];
        EXPECT_GE(std::fabs(dx), 12.0 - 1e-3);
        EXPECT_LE(std::fabs(dx), 24.0 + 1e-3);
    }
}

TEST(SkeletonPoints, FollowsABentTwigAlongItsPath) {
    // An L: down column 10 from row 5 to 30, then along row 30 to column 40. Hops along the path
    // from the end (40, 30), with 8-connectivity cutting the corner: 40 - x on row 30, and
    // 59 - y up column 10 (from (10, 29), a neighbour of (11, 30)). Depth is linear in them and
    // measured on both arms only: the cells between, at the corner and beyond take it too.
    SkeletonPointsFixture f;
    f.params.spacing_mm = 0.0f;
    ASSERT_TRUE(f.configure());
    for (int y = 5; y <= 30; ++y) f.twig(10, y);
    for (int x = 11; x <= 40; ++x) f.twig(x, 30);
    auto hops = [](int x, int y) { return y == 30 ? 40 - x : 59 - y; };
    for (auto [x, y] : {std::pair{10, 8}, std::pair{10, 20}, std::pair{20, 30}, std::pair{35, 30}}) {
        f.seed(x, y, 600 + 2 * hops(x, y));
    }
    auto s = f.run();
    ASSERT_TRUE(s) << s.error().message();
    ASSERT_EQ(s->added, 56u);
    for (std::size_t i = 0; i < f.cloud.size(); ++i) {
        const std::uint32_t cell = f.cloud.pixel()[i];
        const int x = static_cast<int>(cell % kDw), y = static_cast<int>(cell / kDw);
        EXPECT_NEAR(f.cloud.z()[i], 600.0 + 2.0 * hops(x, y), 1e-3) << x << "," << y;
    }
}

TEST(SkeletonPoints, ARegionBeyondCapacityIsTakenInPieces) {
    SkeletonPointsFixture f;
    f.params.spacing_mm = 0.0f;
    f.params.maxRegionCells = 16;
    ASSERT_TRUE(f.configure());
    for (int x = 5; x <= 55; ++x) f.twig(x, 20);
    for (int x = 5; x <= 55; x += 4) f.seed(x, 20, 700);
    auto s = f.run();
    ASSERT_TRUE(s) << s.error().message();
    EXPECT_GT(s->regionsSplit, 0u);
    EXPECT_GT(s->regions, 1u);
    EXPECT_LE(s->added, 51u);
    EXPECT_GE(s->added, 32u);
    for (std::size_t i = 0; i < f.cloud.size(); ++i) EXPECT_NEAR(f.cloud.z()[i], 700.0, 1e-3);
}

// With a distorted colour camera each point still lies on the ray through its cell's centre: the
// colour camera's own projection of the point lands there.
TEST(SkeletonPoints, PointsLieOnTheDistortedColourRayOfTheirCell) {
    SkeletonPointsFixture f;
    f.params.spacing_mm = 0.0f;
    ASSERT_TRUE(f.configure());
    CameraModel colour = colourCamera();
    colour.intrinsics.distortion = {0.12, -0.05, 0.002, -0.001, 0.01};
    SkeletonPoints distorted;
    ASSERT_TRUE(distorted.configure(f.params, colour, 2, RigidTransform::identity(), kDw, kDh, f.arena));
    for (int x = 2; x <= 60; ++x) f.twig(x, 5);  // near the top edge, where distortion is large
    for (int x = 2; x <= 60; x += 3) f.seed(x, 5, 750);
    ASSERT_TRUE(f.run());
    auto s = distorted.process(ConstLabelView::packed(f.skeleton.data(), kDw, kDh), f.grid, f.depthReg.xyz(), f.cloud);
    ASSERT_TRUE(s) << s.error().message();
    ASSERT_EQ(s->added, 59u);
    for (std::size_t i = 0; i < f.cloud.size(); ++i) {
        const std::uint32_t cell = f.cloud.pixel()[i];
        const int x = static_cast<int>(cell % kDw), y = static_cast<int>(cell / kDw);
        Eigen::Vector2d px;
        ASSERT_TRUE(colour.project(Eigen::Vector3d(f.cloud.x()[i], f.cloud.y()[i], f.cloud.z()[i]), px));
        EXPECT_NEAR(px.x(), 2.0 * x + 0.5, 2e-3) << x;
        EXPECT_NEAR(px.y(), 2.0 * y + 0.5, 2e-3) << x;
        EXPECT_NEAR(f.cloud.z()[i], 750.0, 1e-3);
    }
}

TEST(SkeletonPoints, ProcessAllocatesNothing) {
    SkeletonPointsFixture f;
    ASSERT_TRUE(f.configure());
    for (int x = 5; x <= 55; ++x) f.twig(x, 20);
    for (int x : {20, 30, 40}) f.seed(x, 20, 700);
    ASSERT_TRUE(f.run());
    const auto l = ConstLabelView::packed(f.labels.data(), kCw, kCh);
    ASSERT_TRUE(f.grid.process(l, f.depthReg.xyz()));
    test::AllocationGuard guard;
    for (int i = 0; i < 10; ++i) {
        ASSERT_TRUE(f.points.process(ConstLabelView::packed(f.skeleton.data(), kDw, kDh), f.grid,
                                     f.depthReg.xyz(), f.cloud));
    }
    EXPECT_EQ(guard.total(), 0u);
}

TEST(SkeletonPoints, RejectsASkeletonOfTheWrongSize) {
    SkeletonPointsFixture f;
    ASSERT_TRUE(f.configure());
    std::vector<std::uint8_t> small(10 * 10, 0);
    auto s = f.points.process(ConstLabelView::packed(small.data(), 10, 10), f.grid, f.depthReg.xyz(), f.cloud);
    EXPECT_FALSE(s);
}

}  // namespace
}  // namespace pickline::registration
