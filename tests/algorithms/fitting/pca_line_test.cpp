#include "algorithms/fitting/pca_line.hpp"

#include <cmath>
#include <cstring>
#include <vector>

#include <gtest/gtest.h>

#include "algorithms/core/random.hpp"
#include "tests/algorithms/clustering/skeleton_cloud.hpp"
#include "tests/support/alloc_guard.hpp"

namespace pickline::fitting {
namespace {

struct PcaLineFixture {
    Arena arena = std::move(*Arena::create(4u << 20));
    PointCloud cloud;
    PcaLineFitter fitter;
    std::vector<std::int32_t> labels;
    std::vector<PickingLine> lines = std::vector<PickingLine>(16);
    explicit PcaLineFixture(PcaLineParams params = {}) : labels(20000, -1) {
        cloud = *PointCloud::create(arena, 20000, "cloud");
        EXPECT_TRUE(fitter.configure(params, arena));
    }
    void add(const Eigen::Vector3d& p, std::int32_t label) {
        labels[cloud.size()] = label;
        cloud.push(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()),
                   static_cast<std::uint32_t>(cloud.size()));
    }
    Expected<PcaLineStats> fit(std::uint32_t clusters) {
        return fitter.process(cloud, std::span<const std::int32_t>(labels.data(), cloud.size()),
                              clusters, lines);
    }
};

TEST(PcaLine, NoisyLineGivesItsDirectionEndpointsAndHighRatio) {
    PcaLineFixture f;
    Random rng(5);
    const Eigen::Vector3d start(10.0, 50.0, 900.0);                 // lower end (larger y)
    const Eigen::Vector3d dir = Eigen::Vector3d(0.3, -1.0, 0.2).normalized();  // pointing up
    for (int i = 0; i <= 400; ++i) {
        const Eigen::Vector3d noise = test::draw3([&] { return rng.normalish(); });
        f.add(start + (0.25 * i) * dir + 0.3 * noise, 0);
    }
    auto s = f.fit(1);
    ASSERT_TRUE(s);
    ASSERT_EQ(s->fitted, 1u);
    const PickingLine& l = f.lines[0];
    EXPECT_GT(l.direction.cast<double>().dot(dir), std::cos(1.0 * M_PI / 180.0));  // within 1 deg
    EXPECT_NEAR(l.direction.norm(), 1.0f, 1e-6f);
    EXPECT_GT(l.confidence, 0.99f);
    EXPECT_EQ(l.support, 401u);
    EXPECT_EQ(l.clusterId, 0);
    EXPECT_LT((l.p0_mm.cast<double>() - start).norm(), 2.0);
    EXPECT_LT((l.p1_mm.cast<double>() - (start + 100.0 * dir)).norm(), 2.0);
    EXPECT_EQ(l.pickingPoint_mm, l.p1_mm);  // default offset 0: the upper end
    EXPECT_LT(l.p1_mm.y(), l.p0_mm.y());    // p1 is higher: smaller y
}

TEST(PcaLine, IsotropicBlobHasRatioNearOneThird) {
    PcaLineFixture f;
    Random rng(6);
    for (int i = 0; i < 15000; ++i) {
        f.add(test::draw3([&] { return rng.normalish(); }) + Eigen::Vector3d(0.0, 0.0, 900.0), 0);
    }
    auto s = f.fit(1);
    ASSERT_TRUE(s);
    ASSERT_EQ(s->fitted, 1u);
    EXPECT_NEAR(f.lines[0].confidence, 1.0f / 3.0f, 0.02f);
}

TEST(PcaLine, SignConventionPointsUpOrTowardPlusX) {
    PcaLineFixture f;
    // Cluster 0 written top to bottom (decreasing height), cluster 1 horizontal along -x.
    for (int i = 0; i < 20; ++i) f.add(Eigen::Vector3d(0.0, -100.0 + i, 900.0), 0);
    for (int i = 0; i < 20; ++i) f.add(Eigen::Vector3d(50.0 - i, 0.0, 900.0), 1);
    auto s = f.fit(2);
    ASSERT_TRUE(s);
    ASSERT_EQ(s->fitted, 2u);
    EXPECT_EQ(f.lines[0].direction, Eigen::Vector3f(0.0f, -1.0f, 0.0f));
    EXPECT_FLOAT_EQ(f.lines[0].p1_mm.y(), -100.0f);
    EXPECT_FLOAT_EQ(f.lines[0].p0_mm.y(), -81.0f);
    EXPECT_EQ(f.lines[1].direction, Eigen::Vector3f(1.0f, 0.0f, 0.0f));
    EXPECT_FLOAT_EQ(f.lines[1].p0_mm.x(), 31.0f);
    EXPECT_FLOAT_EQ(f.lines[1].p1_mm.x(), 50.0f);
    EXPECT_FLOAT_EQ(f.lines[0].confidence, 1.0f);
}

TEST(PcaLine, OffsetSmallClustersNoiseAndOverflow) {
    PcaLineParams params;
    params.pickingOffset_mm = 5.0f;
    params.minSupport = 10;
    PcaLineFixture f(params);
    for (int i = 0; i < 30; ++i) f.add(Eigen::Vector3d(0.0, -i, 900.0), 0);  // 29 mm long
    for (int i = 0; i < 5; ++i) f.add(Eigen::Vector3d(100.0, -i, 900.0), 1);  // too small
    for (int i = 0; i < 12; ++i) f.add(Eigen::Vector3d(200.0, 0.0, 900.0), 2);  // no spread
    for (int i = 0; i < 12; ++i) f.add(Eigen::Vector3d(300.0 + 7 * i, 17.0 * i, 950.0), -1);  // noise
    for (int i = 0; i < 3; ++i) f.add(Eigen::Vector3d(0.0, 0.0, 0.0), 7);  // label beyond count
    auto s = f.fit(3);
    ASSERT_TRUE(s);
    EXPECT_EQ(s->fitted, 1u);
    EXPECT_EQ(s->droppedSmall, 1u);
    EXPECT_EQ(s->droppedDegenerate, 1u);
    EXPECT_EQ(s->ignoredLabels, 3u);
    EXPECT_EQ(f.lines[0].support, 30u);
    EXPECT_FLOAT_EQ(f.lines[0].pickingPoint_mm.y(), -24.0f);  // 5 mm below the top at -29
    // Offset longer than the segment stops at the lower end.
    params.pickingOffset_mm = 100.0f;
    PcaLineFixture g(params);
    for (int i = 0; i < 30; ++i) g.add(Eigen::Vector3d(0.0, -i, 900.0), 0);
    ASSERT_TRUE(g.fit(1));
    EXPECT_EQ(g.lines[0].pickingPoint_mm, g.lines[0].p0_mm);
    // A full output counts the lines it refused.
    PcaLineFixture h;
    h.lines.resize(1);
    for (int c = 0; c < 3; ++c) {
        for (int i = 0; i < 20; ++i) h.add(Eigen::Vector3d(100.0 * c, -i, 900.0), c);
    }
    auto o = h.fit(3);
    ASSERT_TRUE(o);
    EXPECT_EQ(o->fitted, 1u);
    EXPECT_EQ(o->overflow, 2u);
    EXPECT_FALSE(h.fitter.process(h.cloud, h.labels, 300, h.lines));  // beyond maxClusters
}

constexpr std::uint64_t kGoldenPcaHash = 0xf993c5ef2ed96095ull;

std::uint32_t bitsOf(float v) {
    std::uint32_t b;
    std::memcpy(&b, &v, sizeof b);
    return b;
}

TEST(PcaLine, ProcessDoesNotAllocateAndGoldenBitsHold) {
    PcaLineFixture f;
    Random rng(99);
    for (int c = 0; c < 6; ++c) {
        const double bx = rng.uniform(-300, 300);
        const double by = rng.uniform(-200, 200);
        const double bz = rng.uniform(600, 1100);
        const double tx = rng.uniform(-0.5, 0.5);
        const double tz = rng.uniform(-0.3, 0.3);
        const Eigen::Vector3d base(bx, by, bz);
        const Eigen::Vector3d dir = Eigen::Vector3d(tx, -1.0, tz).normalized();
        for (int i = 0; i < 150; ++i) {
            const Eigen::Vector3d noise = test::draw3([&] { return rng.normalish(); });
            f.add(base + 0.5 * i * dir + 1.5 * noise, c);
        }
    }
    ASSERT_TRUE(f.fit(6));
    test::AllocationGuard guard;
    for (int frame = 0; frame < 100; ++frame) ASSERT_TRUE(f.fit(6));
    EXPECT_EQ(guard.total(), 0u);
    std::uint64_t hash = 1469598103934665603ull;
    for (int i = 0; i < 6; ++i) {
        const PickingLine& l = f.lines[static_cast<std::size_t>(i)];
        for (float v : {l.direction.x(), l.direction.y(), l.direction.z(), l.p0_mm.x(), l.p0_mm.y(),
                        l.p0_mm.z(), l.p1_mm.x(), l.p1_mm.y(), l.p1_mm.z(), l.confidence}) {
            hash = (hash ^ bitsOf(v)) * 1099511628211ull;
        }
    }
    std::printf("golden: pca hash %llx direction0 %a %a %a confidence0 %a\n",
                static_cast<unsigned long long>(hash), static_cast<double>(f.lines[0].direction.x()),
                static_cast<double>(f.lines[0].direction.y()), static_cast<double>(f.lines[0].direction.z()),
                static_cast<double>(f.lines[0].confidence));
    EXPECT_EQ(hash, kGoldenPcaHash);
}

}  // namespace
}  // namespace pickline::fitting
