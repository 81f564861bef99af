#include "algorithms/fitting/ransac_segments.hpp"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/alloc_guard.hpp"

namespace pickline::fitting {
namespace {

struct TrueSegment {
    Eigen::Vector3d a, b;
};

// Points every `step_mm` along each segment with `noise_mm` jitter, plus uniform outliers in a box.
void makeScene(const std::vector<TrueSegment>& segments, double step_mm, double noise_mm,
               std::size_t outliers, std::uint64_t seed, PointCloud& cloud) {
    Random rng(seed);
    cloud.clear();
    for (const TrueSegment& s : segments) {
        const double length = (s.b - s.a).norm();
        const int n = static_cast<int>(length / step_mm);
        for (int i = 0; i <= n; ++i) {
            const Eigen::Vector3d p = s.a + (s.b - s.a) * (i / static_cast<double>(n));
            cloud.push(static_cast<float>(p.x() + noise_mm * rng.normalish()),
                       static_cast<float>(p.y() + noise_mm * rng.normalish()),
                       static_cast<float>(p.z() + noise_mm * rng.normalish()), 0);
        }
    }
    for (std::size_t k = 0; k < outliers; ++k) {
        cloud.push(static_cast<float>(rng.uniform(-300.0, 300.0)), static_cast<float>(rng.uniform(-200.0, 200.0)),
                   static_cast<float>(rng.uniform(600.0, 1100.0)), 0);
    }
}

double angleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    const double c = std::fabs(a.normalized().dot(b.normalized()));
    return std::acos(std::min(1.0, c)) * 180.0 / M_PI;
}

// The detected segment closest to the true one: mean of the endpoint distances to its line.
const Segment3* closest(const std::vector<Segment3>& found, std::uint32_t count, const TrueSegment& t) {
    const Segment3* best = nullptr;
    double bestD = 0.0;
    for (std::uint32_t k = 0; k < count; ++k) {
        const double d = (found[k].nearestOnLine(t.a) - t.a).norm() + (found[k].nearestOnLine(t.b) - t.b).norm();
        if (best == nullptr || d < bestD) {
            best = &found[k];
            bestD = d;
        }
    }
    return best;
}

struct SegmentsFixture {
    Arena arena = std::move(*Arena::create(4u << 20));
    PointCloud cloud = *PointCloud::create(arena, 8192, "cloud");
    RansacSegments ransac;
    std::vector<Segment3> out = std::vector<Segment3>(16);
    std::vector<std::int32_t> labels = std::vector<std::int32_t>(8192);
    Status configure(RansacSegmentsParams p = {}) {
        p.maxPoints = 8192;
        return ransac.configure(p, arena);
    }
};

const std::vector<TrueSegment> kBranches = {
    {{-250.0, -80.0, 800.0}, {50.0, -120.0, 860.0}},
    {{-100.0, 60.0, 900.0}, {200.0, 20.0, 820.0}},
    {{120.0, -150.0, 760.0}, {160.0, 100.0, 780.0}},
    {{-200.0, 150.0, 950.0}, {-60.0, 120.0, 1000.0}},
};

TEST(RansacSegments, FindsKnownSegmentsAmongOutliers) {
    SegmentsFixture f;
    ASSERT_TRUE(f.configure({.maxGap_mm = 40.0f}));  // a stray inlier far along must not stretch it
    makeScene(kBranches, 2.0, 1.5, 150, 7, f.cloud);
    Random random(1);
    auto r = f.ransac.detect(f.cloud, random, f.out, f.labels);
    ASSERT_TRUE(r) << r.error().message();
    ASSERT_GE(r->segments, 4u);
    for (const TrueSegment& t : kBranches) {
        const Segment3* s = closest(f.out, r->segments, t);
        ASSERT_NE(s, nullptr);
        EXPECT_LT(angleDeg(s->direction, t.b - t.a), 3.0);
        EXPECT_LT((s->nearestOnLine(t.a) - t.a).norm(), 5.0);
        // Clipped to its inliers: the ends within a few samples of the true ends (either order).
        const double ends = std::min((s->p0_mm - t.a).norm() + (s->p1_mm - t.b).norm(),
                                     (s->p0_mm - t.b).norm() + (s->p1_mm - t.a).norm());
        EXPECT_LT(ends, 40.0);
        EXPECT_GE(s->direction.dot(Eigen::Vector3d(0.0, -1.0, 0.0)), 0.0);
    }
    // Uniform outliers are sparse: few of them line up as more than 40 inliers.
    EXPECT_LE(r->segments, 6u);
    std::uint32_t labelled = 0;
    for (std::size_t i = 0; i < f.cloud.size(); ++i) labelled += f.labels[i] >= 0 ? 1u : 0u;
    EXPECT_EQ(labelled + r->pointsLeft, f.cloud.size());
}

// The early stop draws far fewer candidates and finds the same branches; confidence 0 draws all
// 4000 for every segment and for the round that finds none.
TEST(RansacSegments, EarlyStopFindsTheSameBranches) {
    for (double confidence : {0.0, 0.999}) {
        SegmentsFixture f;
        ASSERT_TRUE(f.configure({.confidence = confidence}));
        makeScene(kBranches, 2.0, 1.0, 100, 11, f.cloud);
        Random random(5);
        auto r = f.ransac.detect(f.cloud, random, f.out);
        ASSERT_TRUE(r);
        ASSERT_GE(r->segments, 4u);
        for (const TrueSegment& t : kBranches) {
            const Segment3* s = closest(f.out, r->segments, t);
            // 5 degrees: aarch64 draws another sample set here (3.7 degrees seen under qemu, under 3
            // on x86_64), still the same branch.
            EXPECT_LT(angleDeg(s->direction, t.b - t.a), 5.0) << "confidence " << confidence;
            EXPECT_LT((s->nearestOnLine(t.a) - t.a).norm(), 5.0) << "confidence " << confidence;
        }
        if (confidence == 0.0) {
            EXPECT_EQ(r->candidates, 4000u * (r->segments + 1u));
        } else {
            EXPECT_LT(r->candidates, 1000u * (r->segments + 1u));
        }
    }
}

// With a 40 mm gap limit, two collinear pieces 120 mm apart are two segments, not one across the
// gap; with no gap limit (the paper) they are one.
TEST(RansacSegments, GapsSplitCollinearPieces) {
    const std::vector<TrueSegment> pieces = {{{-200.0, 0.0, 800.0}, {-20.0, 0.0, 800.0}},
                                             {{100.0, 0.0, 800.0}, {260.0, 0.0, 800.0}}};
    SegmentsFixture f;
    ASSERT_TRUE(f.configure({.maxGap_mm = 40.0f}));
    makeScene(pieces, 2.0, 1.0, 0, 4, f.cloud);
    Random random(2);
    auto r = f.ransac.detect(f.cloud, random, f.out);
    ASSERT_TRUE(r);
    ASSERT_EQ(r->segments, 2u);
    for (const TrueSegment& t : pieces) {
        const Segment3* s = closest(f.out, r->segments, t);
        const double ends = std::min((s->p0_mm - t.a).norm() + (s->p1_mm - t.b).norm(),
                                     (s->p0_mm - t.b).norm() + (s->p1_mm - t.a).norm());
        EXPECT_LT(ends, 10.0);
    }
    SegmentsFixture whole;
    ASSERT_TRUE(whole.configure({.maxGap_mm = 0.0f}));
    makeScene(pieces, 2.0, 1.0, 0, 4, whole.cloud);
    Random again(2);
    auto one = whole.ransac.detect(whole.cloud, again, whole.out);
    ASSERT_TRUE(one);
    EXPECT_EQ(one->segments, 1u);
    EXPECT_NEAR((whole.out[0].p1_mm - whole.out[0].p0_mm).norm(), 460.0, 10.0);
}

TEST(RansacSegments, StopsBelowMinInliers) {
    SegmentsFixture f;
    ASSERT_TRUE(f.configure());
    // 30 points on a line: at most 30 inliers, not more than 40.
    makeScene({{{0.0, 0.0, 800.0}, {58.0, 0.0, 800.0}}}, 2.0, 0.0, 0, 1, f.cloud);
    Random random(1);
    auto r = f.ransac.detect(f.cloud, random, f.out);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->segments, 0u);
    EXPECT_EQ(r->pointsLeft, f.cloud.size());
}

TEST(RansacSegments, PaperCandidatesWithoutRefit) {
    SegmentsFixture f;
    ASSERT_TRUE(f.configure({.refit = false}));
    makeScene(kBranches, 2.0, 0.5, 50, 3, f.cloud);
    Random random(9);
    auto r = f.ransac.detect(f.cloud, random, f.out);
    ASSERT_TRUE(r);
    ASSERT_GE(r->segments, 4u);
    for (const TrueSegment& t : kBranches) {
        const Segment3* s = closest(f.out, r->segments, t);
        // Two sampled points within 15 mm of the axis fix the direction only roughly.
        EXPECT_LT(angleDeg(s->direction, t.b - t.a), 8.0);
    }
}

TEST(RansacSegments, SameSeedSameSegmentsAndNoAllocation) {
    SegmentsFixture f;
    ASSERT_TRUE(f.configure());
    makeScene(kBranches, 2.0, 1.0, 100, 5, f.cloud);
    Random a(77);
    auto first = f.ransac.detect(f.cloud, a, f.out);
    ASSERT_TRUE(first);
    const std::vector<Segment3> kept(f.out.begin(), f.out.begin() + first->segments);
    test::AllocationGuard guard;
    Random b(77);
    auto second = f.ransac.detect(f.cloud, b, f.out);
    EXPECT_EQ(guard.total(), 0u);
    ASSERT_TRUE(second);
    ASSERT_EQ(second->segments, first->segments);
    for (std::uint32_t k = 0; k < first->segments; ++k) {
        EXPECT_EQ(f.out[k].p0_mm, kept[k].p0_mm);
        EXPECT_EQ(f.out[k].p1_mm, kept[k].p1_mm);
        EXPECT_EQ(f.out[k].inliers, kept[k].inliers);
    }
}

// Four branches into room for two: two segments, the third counted as overflow, its points left.
TEST(RansacSegments, FullOutputIsCounted) {
    SegmentsFixture f;
    ASSERT_TRUE(f.configure());
    makeScene(kBranches, 2.0, 1.0, 0, 5, f.cloud);
    std::vector<Segment3> two(2);
    Random random(3);
    auto r = f.ransac.detect(f.cloud, random, two);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->segments, 2u);
    EXPECT_EQ(r->overflow, 1u);
    EXPECT_GT(r->pointsLeft, 0u);
}

TEST(RansacSegments, RejectsBadParametersAndCapacity) {
    SegmentsFixture f;
    EXPECT_FALSE(f.ransac.configure({.inlierThreshold_mm = 0.0f}, f.arena));
    EXPECT_FALSE(f.ransac.configure({.iterations = 0}, f.arena));
    EXPECT_FALSE(f.ransac.configure({.maxGap_mm = -1.0f}, f.arena));
    EXPECT_FALSE(f.ransac.configure({.confidence = 1.0}, f.arena));
    RansacSegments small;
    ASSERT_TRUE(small.configure({.maxPoints = 10}, f.arena));
    makeScene(kBranches, 2.0, 1.0, 0, 5, f.cloud);
    Random random(3);
    EXPECT_FALSE(small.detect(f.cloud, random, f.out));
}

}  // namespace
}  // namespace pickline::fitting
