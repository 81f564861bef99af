#include "algorithms/pipelines/litchi_branch/litchi_branch_pipeline.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include "algorithms/core/labels.hpp"
#include "tests/support/alloc_guard.hpp"

namespace pickline::pipelines {
namespace {

constexpr int kW = 512;
constexpr int kH = 424;

CameraModel camera() {
    CameraModel m;
    m.intrinsics = {kW, kH, 365.0, 365.0, 256.0, 212.0, {0, 0, 0, 0, 0}};
    return m;
}

// A flat scene facing the camera: twigs drawn as 3-pixel-wide segments carrying a fruit blob at
// their lower end, at a depth that changes linearly along each twig.
struct Twig {
    double u0, v0, z0;  // upper end (smaller v)
    double u1, v1, z1;  // lower end, where the bunch hangs
};

struct Scene {
    std::vector<std::uint16_t> depth = std::vector<std::uint16_t>(kW * kH, 0);
    std::vector<std::uint8_t> labels = std::vector<std::uint8_t>(kW * kH, kLabelBackground);
};

Scene render(const std::vector<Twig>& twigs) {
    Scene s;
    for (const Twig& t : twigs) {
        const int steps = 400;
        for (int i = 0; i <= steps; ++i) {
            const double a = i / static_cast<double>(steps);
            const double u = t.u0 + a * (t.u1 - t.u0);
            const double v = t.v0 + a * (t.v1 - t.v0);
            const double z = t.z0 + a * (t.z1 - t.z0);
            for (int dy = -1; dy <= 1; ++dy) {
                for (int dx = -1; dx <= 1; ++dx) {
                    const int x = static_cast<int>(std::lround(u)) + dx;
                    const int y = static_cast<int>(std::lround(v)) + dy;
                    if (x < 0 || y < 0 || x >= kW || y >= kH) continue;
                    s.labels[static_cast<std::size_t>(y * kW + x)] = kLabelTwig;
                    s.depth[static_cast<std::size_t>(y * kW + x)] = static_cast<std::uint16_t>(std::lround(z));
                }
            }
        }
        // The bunch: a disc of fruit below the lower end.
        for (int dy = -8; dy <= 8; ++dy) {
            for (int dx = -8; dx <= 8; ++dx) {
                if (dx * dx + dy * dy > 64) continue;
                const int x = static_cast<int>(std::lround(t.u1)) + dx;
                const int y = static_cast<int>(std::lround(t.v1)) + 10 + dy;
                if (x < 0 || y < 0 || x >= kW || y >= kH) continue;
                s.labels[static_cast<std::size_t>(y * kW + x)] = kLabelFruit;
                s.depth[static_cast<std::size_t>(y * kW + x)] = static_cast<std::uint16_t>(std::lround(t.z1 - 10));
            }
        }
    }
    return s;
}

Eigen::Vector3d point(double u, double v, double z) {
    return {(u - 256.0) / 365.0 * z, (v - 212.0) / 365.0 * z, z};
}

struct Fixture {
    Arena arena = std::move(*Arena::create(64u << 20));
    LitchiBranchPipeline pipeline;
    LitchiBranchParams params;
    std::vector<PickingLine> lines = std::vector<PickingLine>(16);

    // The scenes here are drawn at depth resolution with the colour camera equal to the depth
    // camera: the paper's geometry (the colour-grid geometry has its own tests below).
    Status configure(LitchiBranchGeometry geometry = LitchiBranchGeometry::kDepthAligned) {
        params.geometry = geometry;
        params.clustering.maxPoints = 4096;
        return pipeline.configure(params, camera(), camera(), RigidTransform::identity(), arena);
    }
};

double angleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    const double c = std::min(1.0, std::fabs(a.normalized().dot(b.normalized())));
    return std::acos(c) * 180.0 / M_PI;
}

TEST(LitchiBranchPipeline, FindsOneLinePerFruitBearingTwig) {
    const std::vector<Twig> twigs = {
        {100, 60, 860, 120, 200, 880},
        {260, 50, 900, 250, 210, 880},
        {400, 70, 920, 430, 230, 940},
    };
    // Depths within 10 % of each other: the paper's MinPts is the mean neighbour count over the
    // whole cloud, so a twig much farther (sparser in mm) than the rest falls below it as noise.
    // A fruitless twig far from any fruit: removed by the 7x7 rule.
    std::vector<Twig> all = twigs;
    Scene s = render(all);
    for (int x = 150; x < 350; ++x) {
        for (int y = 380; y < 383; ++y) {
            s.labels[static_cast<std::size_t>(y * kW + x)] = kLabelTwig;
            s.depth[static_cast<std::size_t>(y * kW + x)] = 900;
        }
    }
    // The twigs are 340-400 mm long, more than the acceptance's default bound (250 mm, the
    // generated scenes' fruit-bearing branches): with it the three lines are dropped as too long.
    {
        Fixture bounded;
        ASSERT_TRUE(bounded.configure());
        auto r = bounded.pipeline.process(ConstDepthView::packed(s.depth.data(), kW, kH),
                                          ConstLabelView::packed(s.labels.data(), kW, kH), bounded.lines);
        ASSERT_TRUE(r) << r.error().message();
        EXPECT_EQ(r->lines.fitted, 0u);
        EXPECT_EQ(r->acceptance.tooLong, 3u);
    }
    Fixture f;
    f.params.acceptance.maxLength_mm = 0.0f;
    ASSERT_TRUE(f.configure());
    auto report = f.pipeline.process(ConstDepthView::packed(s.depth.data(), kW, kH),
                                     ConstLabelView::packed(s.labels.data(), kW, kH), f.lines);
    ASSERT_TRUE(report) << report.error().message();
    EXPECT_EQ(report->acceptance.accepted, 3u) << "fruit at each twig's lower end";
    EXPECT_EQ(report->twigRegions, 4u);
    EXPECT_EQ(report->twigRegionsKept, 3u);
    ASSERT_EQ(report->lines.fitted, 3u) << "clusters " << report->clustering.clusterCount;
    for (const Twig& t : twigs) {
        const Eigen::Vector3d upper = point(t.u0, t.v0, t.z0);
        const Eigen::Vector3d lower = point(t.u1, t.v1, t.z1);
        const Eigen::Vector3d truth = upper - lower;  // points up (-y)
        bool matched = false;
        for (std::uint32_t i = 0; i < report->lines.fitted; ++i) {
            const PickingLine& l = f.lines[i];
            if ((l.pickingPoint_mm.cast<double>() - upper).norm() > 30.0) continue;
            matched = true;
            EXPECT_LT(angleDeg(l.direction.cast<double>(), truth), 3.0);
            EXPECT_GT(l.direction.cast<double>().dot(truth), 0.0) << "direction must point up";
            EXPECT_GT(l.confidence, 0.9f);
            EXPECT_LT((l.p0_mm.cast<double>() - lower).norm(), 30.0);
            EXPECT_GT(l.support, 50u);
        }
        EXPECT_TRUE(matched) << "no line near the twig at u=" << t.u0;
    }
}

TEST(LitchiBranchPipeline, EmptyAndAllOutOfRangeFramesGiveNoLines) {
    Fixture f;
    ASSERT_TRUE(f.configure());
    Scene empty;
    auto r = f.pipeline.process(ConstDepthView::packed(empty.depth.data(), kW, kH),
                                ConstLabelView::packed(empty.labels.data(), kW, kH), f.lines);
    ASSERT_TRUE(r) << r.error().message();
    EXPECT_EQ(r->lines.fitted, 0u);
    Scene far = render({{100, 60, 2000, 120, 200, 2000}});
    auto r2 = f.pipeline.process(ConstDepthView::packed(far.depth.data(), kW, kH),
                                 ConstLabelView::packed(far.labels.data(), kW, kH), f.lines);
    ASSERT_TRUE(r2);
    EXPECT_EQ(r2->lines.fitted, 0u);
    EXPECT_EQ(r2->registration.valid, 0u);
}

TEST(LitchiBranchPipeline, WrongSizedInputIsAnError) {
    Fixture f;
    ASSERT_TRUE(f.configure());
    std::vector<std::uint16_t> depth(640 * 480, 900);
    Scene s;
    auto r = f.pipeline.process(ConstDepthView::packed(depth.data(), 640, 480),
                                ConstLabelView::packed(s.labels.data(), kW, kH), f.lines);
    EXPECT_FALSE(r);
}

class LitchiBranchSteadyState : public ::testing::TestWithParam<LitchiBranchGeometry> {};

TEST_P(LitchiBranchSteadyState, AllocatesNothingAndRepeatsExactly) {
    const Scene s = render({{100, 60, 800, 120, 200, 820}, {260, 50, 900, 250, 210, 880}});
    Fixture f;
    f.params.acceptance.maxLength_mm = 0.0f;  // twigs of about 300 mm; see above
    ASSERT_TRUE(f.configure(GetParam()));
    auto depth = ConstDepthView::packed(s.depth.data(), kW, kH);
    auto labels = ConstLabelView::packed(s.labels.data(), kW, kH);
    auto first = f.pipeline.process(depth, labels, f.lines);
    ASSERT_TRUE(first);
    // The depth-resolution scene gives the paper's geometry lines (the colour-grid one, drawn at
    // depth resolution, gives none, as before the acceptance step).
    if (GetParam() == LitchiBranchGeometry::kDepthAligned) {
        ASSERT_GT(first->lines.fitted, 0u);
    }
    const PickingLine reference = f.lines[0];
    test::AllocationGuard guard;
    for (int i = 0; i < 20; ++i) {
        auto r = f.pipeline.process(depth, labels, f.lines);
        ASSERT_TRUE(r);
        ASSERT_EQ(r->lines.fitted, first->lines.fitted);
    }
    EXPECT_EQ(guard.total(), 0u);
    EXPECT_EQ(f.lines[0].direction, reference.direction);
    EXPECT_EQ(f.lines[0].p1_mm, reference.p1_mm);
}

INSTANTIATE_TEST_SUITE_P(BothGeometries, LitchiBranchSteadyState,
                         ::testing::Values(LitchiBranchGeometry::kDepthAligned,
                                           LitchiBranchGeometry::kColourGrid));

class LitchiBranchSizing : public ::testing::TestWithParam<LitchiBranchGeometry> {};

TEST_P(LitchiBranchSizing, SizingPassMatchesTheRealArena) {
    LitchiBranchParams params;
    params.clustering.maxPoints = 4096;
    params.geometry = GetParam();
    Arena sizer = Arena::sizing();
    LitchiBranchPipeline a;
    ASSERT_TRUE(a.configure(params, camera(), camera(), RigidTransform::identity(), sizer));
    auto real = Arena::create(sizer.used());
    ASSERT_TRUE(real);
    LitchiBranchPipeline b;
    ASSERT_TRUE(b.configure(params, camera(), camera(), RigidTransform::identity(), *real));
    EXPECT_EQ(real->used(), sizer.used());
}

INSTANTIATE_TEST_SUITE_P(BothGeometries, LitchiBranchSizing,
                         ::testing::Values(LitchiBranchGeometry::kDepthAligned,
                                           LitchiBranchGeometry::kColourGrid));

}  // namespace
}  // namespace pickline::pipelines
