#include "algorithms/pipelines/litchi_branch/line_acceptance.hpp"

#include <cstdint>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "algorithms/core/arena.hpp"
#include "algorithms/core/labels.hpp"
#include "algorithms/registration/depth_registration.hpp"
#include "tests/algorithms/registration/twin_cameras.hpp"
#include "tests/support/alloc_guard.hpp"

namespace pickline::pipelines {
namespace {

using namespace registration::twin;  // NOLINT(google-build-using-namespace): the tests' camera pair

constexpr float kZ_mm = 800.0f;  // a depth pixel is 800 / 60 = 13.3 mm across here

// A flat wall at 800 mm with a fruit of depth pixels (30..33, 30..33); the colour labels are twice
// as fine, so the colour grid at scale 2 has the depth image's cells.
struct AcceptanceScene {
    Arena arena = std::move(*Arena::create(8u << 20));
    registration::DepthRegistration depthReg;
    registration::ColourGridRegistration grid;
    std::vector<std::uint16_t> depth = std::vector<std::uint16_t>(kDw * kDh, 800);
    std::vector<std::uint8_t> colourLabels = std::vector<std::uint8_t>(kCw * kCh, kLabelBackground);
    std::vector<std::uint8_t> depthLabels = std::vector<std::uint8_t>(kDw * kDh, kLabelBackground);

    explicit AcceptanceScene(std::uint16_t fruitDepth_mm = 800) {
        for (int v = 30; v <= 33; ++v) {
            for (int u = 30; u <= 33; ++u) {
                depth[static_cast<std::size_t>(v * kDw + u)] = fruitDepth_mm;
                depthLabels[static_cast<std::size_t>(v * kDw + u)] = kLabelFruit;
                for (int dy = 0; dy < 2; ++dy) {
                    for (int dx = 0; dx < 2; ++dx) {
                        colourLabels[static_cast<std::size_t>((2 * v + dy) * kCw + 2 * u + dx)] = kLabelFruit;
                    }
                }
            }
        }
    }
    Status run() {
        PICKLINE_TRY(depthReg.configure({}, depthCamera(), colourCamera(), RigidTransform::identity(), arena));
        registration::ColourGridParams p;
        p.scale = 2;
        PICKLINE_TRY(grid.configure(p, depthCamera(), colourCamera(), RigidTransform::identity(), arena));
        auto l = ConstLabelView::packed(colourLabels.data(), kCw, kCh);
        auto r = depthReg.process(ConstDepthView::packed(depth.data(), kDw, kDh), l);
        if (!r) return std::unexpected(r.error());
        auto g = grid.process(l, depthReg.xyz());
        if (!g) return std::unexpected(g.error());
        return {};
    }
    FruitSamples onGrid() const { return {grid.labels(), &grid, depthReg.xyz()}; }
    FruitSamples atDepthResolution() const {
        return {ConstLabelView::packed(depthLabels.data(), kDw, kDh), nullptr, depthReg.xyz()};
    }
};

// The depth-frame point seen at depth pixel (u, v) at depth z.
Eigen::Vector3f at(float u, float v, float z = kZ_mm) {
    return {(u - 31.5f) / 60.0f * z, (v - 23.5f) / 60.0f * z, z};
}

PickingLine line(const Eigen::Vector3f& lower, const Eigen::Vector3f& upper, float confidence, int id) {
    PickingLine l;
    l.clusterId = id;
    l.p0_mm = lower;
    l.p1_mm = upper;
    l.pickingPoint_mm = upper;
    l.direction = (upper - lower).normalized();
    l.confidence = confidence;
    l.support = 20;
    return l;
}

LineAcceptance configured(const LineAcceptanceParams& p, bool grid = true) {
    LineAcceptance a;
    const Status s = grid ? a.configure(p, colourCamera().intrinsics, RigidTransform::identity(), 2)
                          : a.configure(p, depthCamera().intrinsics, RigidTransform::identity(), 1);
    EXPECT_TRUE(s) << s.error().message();
    return a;
}

TEST(LineAcceptance, DefaultsAcceptEveryLine) {
    AcceptanceScene s;
    ASSERT_TRUE(s.run());
    const LineAcceptance a = configured({});
    std::vector<PickingLine> lines = {line(at(5, 40), at(5, 5), 0.2f, 0), line(at(50, 10), at(50, 9), 1.0f, 1)};
    auto r = a.process(lines, 2, s.onGrid());
    ASSERT_TRUE(r) << r.error().message();
    EXPECT_EQ(r->accepted, 2u);
    EXPECT_EQ(lines[0].clusterId, 0);
    EXPECT_EQ(lines[1].clusterId, 1);
}

TEST(LineAcceptance, EachRuleDropsItsLineAndTheRestKeepTheirOrder) {
    AcceptanceScene s;
    ASSERT_TRUE(s.run());
    LineAcceptanceParams p;
    p.minContribution = 0.8f;
    p.minLength_mm = 40.0f;
    p.maxLength_mm = 200.0f;
    p.fruitRadius_mm = 30.0f;
    const LineAcceptance a = configured(p);
    // Lower ends two depth pixels (26.7 mm) above the fruit's top row, or far from it.
    std::vector<PickingLine> lines = {
        line(at(31, 28), at(31, 20), 0.95f, 0),   // 107 mm, fruit below: kept
        line(at(31, 28), at(31, 20), 0.70f, 1),   // contribution below 0.8
        line(at(31, 28), at(31, 26), 0.95f, 2),   // 27 mm: too short
        line(at(31, 28), at(31, 5), 0.95f, 3),    // 307 mm: too long
        line(at(10, 28), at(10, 20), 0.95f, 4),   // no fruit near its lower end
        line(at(31, 20), at(31, 28), 0.95f, 5),   // the fruit at its upper end only
        line(at(32, 29), at(33, 18), 0.90f, 6),   // kept
    };
    auto r = a.process(lines, static_cast<std::uint32_t>(lines.size()), s.onGrid());
    ASSERT_TRUE(r) << r.error().message();
    EXPECT_EQ(r->accepted, 2u);
    EXPECT_EQ(r->lowContribution, 1u);
    EXPECT_EQ(r->tooShort, 1u);
    EXPECT_EQ(r->tooLong, 1u);
    EXPECT_EQ(r->noFruitAtLowerEnd, 2u);
    EXPECT_EQ(lines[0].clusterId, 0);
    EXPECT_EQ(lines[1].clusterId, 6);
}

TEST(LineAcceptance, FruitDistanceIsInThreeDimensionsNotInTheImage) {
    LineAcceptanceParams p;
    p.fruitRadius_mm = 30.0f;
    const Eigen::Vector3f lower = at(31, 28);
    {
        AcceptanceScene s;  // fruit at the wall's depth, 26.7 mm below the lower end
        ASSERT_TRUE(s.run());
        EXPECT_TRUE(configured(p).fruitNear(lower, s.onGrid()));
        p.fruitRadius_mm = 20.0f;
        EXPECT_FALSE(configured(p).fruitNear(lower, s.onGrid()));
        p.fruitRadius_mm = 30.0f;
    }
    {
        AcceptanceScene s(950);  // the same image position, 150 mm behind: a line whose depth is wrong
        ASSERT_TRUE(s.run());
        EXPECT_FALSE(configured(p).fruitNear(lower, s.onGrid()));
        EXPECT_TRUE(configured(p).fruitNear(at(31, 29, 950.0f), s.onGrid()));  // 15.8 mm above it
    }
    {
        // Of the 16 fruit samples, 3 lie within 30 mm (26.7, 29.8, 29.8), 5 within 41 mm.
        AcceptanceScene s;
        ASSERT_TRUE(s.run());
        p.minFruitSamples = 3;
        EXPECT_TRUE(configured(p).fruitNear(lower, s.onGrid()));
        p.minFruitSamples = 4;
        EXPECT_FALSE(configured(p).fruitNear(lower, s.onGrid()));
        p.fruitRadius_mm = 41.0f;
        EXPECT_TRUE(configured(p).fruitNear(lower, s.onGrid()));
        p.fruitRadius_mm = 30.0f;
        p.minFruitSamples = 1;
    }
    {
        AcceptanceScene s(0);  // fruit pixels without depth give no sample
        ASSERT_TRUE(s.run());
        EXPECT_FALSE(configured(p).fruitNear(lower, s.onGrid()));
    }
}

TEST(LineAcceptance, DepthResolutionMapGivesTheSameAnswers) {
    AcceptanceScene s;
    ASSERT_TRUE(s.run());
    LineAcceptanceParams p;
    p.fruitRadius_mm = 30.0f;
    const LineAcceptance grid = configured(p, true);
    const LineAcceptance depth = configured(p, false);
    for (int v = 20; v < 40; ++v) {
        for (int u = 20; u < 44; ++u) {
            const Eigen::Vector3f q = at(static_cast<float>(u), static_cast<float>(v));
            EXPECT_EQ(grid.fruitNear(q, s.onGrid()), depth.fruitNear(q, s.atDepthResolution()))
                << "at (" << u << ", " << v << ")";
        }
    }
    // Points off the image or behind the camera find nothing and do not read outside the map.
    EXPECT_FALSE(depth.fruitNear(at(-500, 30), s.atDepthResolution()));
    EXPECT_FALSE(depth.fruitNear(Eigen::Vector3f(0, 0, -100), s.atDepthResolution()));
}

TEST(LineAcceptance, BadParametersAndInputsAreErrors) {
    LineAcceptance a;
    const Intrinsics c = colourCamera().intrinsics;
    EXPECT_FALSE(a.configure({.minContribution = 1.5f}, c, RigidTransform::identity(), 2));
    EXPECT_FALSE(a.configure({.minLength_mm = -1.0f}, c, RigidTransform::identity(), 2));
    EXPECT_FALSE(a.configure({.minLength_mm = 50.0f, .maxLength_mm = 40.0f}, c, RigidTransform::identity(), 2));
    EXPECT_FALSE(a.configure({.minFruitSamples = 0}, c, RigidTransform::identity(), 2));
    EXPECT_FALSE(a.configure({.maxWindowCells = 0}, c, RigidTransform::identity(), 2));
    EXPECT_FALSE(a.configure({}, c, RigidTransform::identity(), 0));
    std::vector<PickingLine> lines(2);
    AcceptanceScene s;
    ASSERT_TRUE(s.run());
    EXPECT_FALSE(a.process(lines, 1, s.onGrid())) << "process() before configure()";
    ASSERT_TRUE(a.configure({.fruitRadius_mm = 30.0f}, c, RigidTransform::identity(), 2));
    EXPECT_FALSE(a.process(lines, 3, s.onGrid())) << "more lines than the span holds";
    // Without a grid the labels must be the XYZ planes' size.
    std::vector<std::uint8_t> small(16, kLabelFruit);
    const FruitSamples wrong{ConstLabelView::packed(small.data(), 4, 4), nullptr, s.depthReg.xyz()};
    EXPECT_FALSE(a.process(lines, 1, wrong));
}

TEST(LineAcceptance, ProcessAllocatesNothing) {
    AcceptanceScene s;
    ASSERT_TRUE(s.run());
    const LineAcceptance a = configured({.minContribution = 0.5f, .fruitRadius_mm = 30.0f});
    std::vector<PickingLine> lines(32, line(at(31, 28), at(31, 20), 0.95f, 0));
    test::AllocationGuard guard;
    auto r = a.process(lines, 32, s.onGrid());
    EXPECT_EQ(guard.total(), 0u);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->accepted, 32u);
}

}  // namespace
}  // namespace pickline::pipelines
