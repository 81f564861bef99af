#include "algorithms/clustering/dbscan.hpp"

#include <vector>

#include <gtest/gtest.h>

#include "tests/algorithms/clustering/brute_force.hpp"
#include "tests/algorithms/clustering/skeleton_cloud.hpp"
#include "tests/support/alloc_guard.hpp"

namespace pickline::clustering {
namespace {

struct DbscanFixture {
    Arena arena = std::move(*Arena::create(16u << 20));
    PointCloud cloud;
    Dbscan dbscan;
    std::vector<std::int32_t> labels;
    explicit DbscanFixture(std::size_t capacity) : labels(capacity) {
        cloud = *PointCloud::create(arena, capacity, "cloud");
        EXPECT_TRUE(dbscan.configure(capacity, arena));
    }
};

TEST(Dbscan, PartitionsEqualBruteForceReference) {
    DbscanFixture f(3000);
    const CoreDefinition rules[] = {{CoreRule::kGreaterThan, true}, {CoreRule::kAtLeast, true},
                                    {CoreRule::kGreaterThan, false}};
    for (std::uint64_t seed : {1u, 2u, 3u}) {
        test::makeSkeletonCloud({.points = 1500, .branches = 6, .seed = seed}, f.cloud);
        for (float eps : {3.0f, 6.5f, 15.0f}) {
            for (std::uint32_t minPts : {2u, 4u, 9u}) {
                for (const CoreDefinition& core : rules) {
                    auto r = f.dbscan.process(f.cloud, {eps, minPts, core}, f.labels);
                    ASSERT_TRUE(r);
                    std::uint32_t clusters = 0;
                    const auto ref = test::bruteDbscan(f.cloud, eps, minPts, core, &clusters);
                    ASSERT_EQ(r->clusterCount, clusters);
                    for (std::size_t i = 0; i < f.cloud.size(); ++i) {
                        ASSERT_EQ(f.labels[i], ref[i]) << "seed " << seed << " eps " << eps
                                                       << " minPts " << minPts << " point " << i;
                    }
                }
            }
        }
    }
}

// Five points 1 mm apart on a line, eps 1 mm: the inner points have |N| = 3 (self included),
// the ends 2. The three conventions differ exactly here.
TEST(Dbscan, CoreRuleConventions) {
    DbscanFixture f(8);
    for (int i = 0; i < 5; ++i) f.cloud.push(static_cast<float>(i), 0.0f, 900.0f, 0);
    auto paper = f.dbscan.process(f.cloud, {1.0f, 3, {CoreRule::kGreaterThan, true}}, f.labels);
    ASSERT_TRUE(paper);
    EXPECT_EQ(paper->clusterCount, 0u);  // 3 > 3 is false: no core object
    EXPECT_EQ(paper->noisePoints, 5u);

    auto sklearn = f.dbscan.process(f.cloud, {1.0f, 3, {CoreRule::kAtLeast, true}}, f.labels);
    ASSERT_TRUE(sklearn);
    EXPECT_EQ(sklearn->clusterCount, 1u);
    EXPECT_EQ(sklearn->corePoints, 3u);  // the ends are border points
    for (int i = 0; i < 5; ++i) EXPECT_EQ(f.labels[static_cast<std::size_t>(i)], 0);

    auto paperSelfless = f.dbscan.process(f.cloud, {1.0f, 2, {CoreRule::kAtLeast, false}}, f.labels);
    ASSERT_TRUE(paperSelfless);
    EXPECT_EQ(paperSelfless->corePoints, 3u);  // two others within eps
    auto greater2 = f.dbscan.process(f.cloud, {1.0f, 2, {CoreRule::kGreaterThan, true}}, f.labels);
    ASSERT_TRUE(greater2);
    EXPECT_EQ(greater2->corePoints, 3u);  // 3 > 2
}

TEST(Dbscan, BorderPointGoesToTheLowerSeedCluster) {
    DbscanFixture f(16);
    // Two groups 0..2 and 4..6 mm (x); the point at 3 mm has |N| = 3 (not core at 4) but lies within
    // eps of the cores at 2 and 4 mm. All values exact in binary.
    const float xs[] = {0.0f, 0.5f, 1.0f, 1.5f, 2.0f, 3.0f, 4.0f, 4.5f, 5.0f, 5.5f, 6.0f};
    for (float x : xs) f.cloud.push(x, 0.0f, 900.0f, 0);
    auto r = f.dbscan.process(f.cloud, {1.0f, 4, {CoreRule::kAtLeast, true}}, f.labels);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->clusterCount, 2u);
    EXPECT_EQ(f.labels[5], 0);  // reached first from cluster 0
    EXPECT_EQ(f.labels[6], 1);
    EXPECT_EQ(f.labels[0], 0);
}

TEST(Dbscan, RejectsBadParameters) {
    DbscanFixture f(4);
    f.cloud.push(0, 0, 900, 0);
    EXPECT_FALSE(f.dbscan.process(f.cloud, {0.0f, 2, {}}, f.labels));
    std::vector<std::int32_t> few;
    EXPECT_FALSE(f.dbscan.process(f.cloud, {1.0f, 2, {}}, few));
}

TEST(Dbscan, ProcessDoesNotAllocate) {
    DbscanFixture f(6000);
    test::makeSkeletonCloud({.points = 5000, .seed = 4}, f.cloud);
    ASSERT_TRUE(f.dbscan.process(f.cloud, {8.0f, 5, {}}, f.labels));
    test::AllocationGuard guard;
    std::uint32_t clusters = 0;
    for (int frame = 0; frame < 20; ++frame) {
        auto r = f.dbscan.process(f.cloud, {8.0f, 5, {}}, f.labels);
        ASSERT_TRUE(r);
        clusters = r->clusterCount;
    }
    EXPECT_EQ(guard.total(), 0u);
    EXPECT_GT(clusters, 0u);
}

}  // namespace
}  // namespace pickline::clustering

namespace pickline::clustering {
namespace {

DbscanParams withKernel(float eps, std::uint32_t minPts, CoreDefinition core, Kernel kernel) {
    DbscanParams p{eps, minPts, core};
    p.kernel = kernel;
    return p;
}

// Both kernels on one cloud: the same labels (cluster ids included) and counts.
void expectKernelsAgree(DbscanFixture& f, float eps, std::uint32_t minPts, CoreDefinition core,
                        const char* what) {
    auto v = f.dbscan.process(f.cloud, withKernel(eps, minPts, core, Kernel::kVector), f.labels);
    ASSERT_TRUE(v);
    const std::vector<std::int32_t> vectorLabels(f.labels.begin(),
                                                 f.labels.begin() + static_cast<std::ptrdiff_t>(f.cloud.size()));
    auto s = f.dbscan.process(f.cloud, withKernel(eps, minPts, core, Kernel::kScalar), f.labels);
    ASSERT_TRUE(s);
    EXPECT_EQ(v->clusterCount, s->clusterCount) << what;
    EXPECT_EQ(v->corePoints, s->corePoints) << what;
    EXPECT_EQ(v->noisePoints, s->noisePoints) << what;
    for (std::size_t i = 0; i < f.cloud.size(); ++i) {
        ASSERT_EQ(vectorLabels[i], f.labels[i]) << what << " eps " << eps << " minPts " << minPts
                                                << " point " << i;
    }
}

TEST(DbscanKernels, VectorEqualsScalarOnSkeletonAndBoxClouds) {
    DbscanFixture f(6000);
    const CoreDefinition rules[] = {{CoreRule::kGreaterThan, true}, {CoreRule::kAtLeast, true},
                                    {CoreRule::kGreaterThan, false}};
    int clustered = 0;
    for (std::uint64_t seed : {5u, 6u, 7u}) {
        test::makeSkeletonCloud({.points = 5000, .branches = 12, .seed = seed}, f.cloud);
        for (float eps : {2.0f, 6.0f, 14.0f}) {
            for (std::uint32_t minPts : {1u, 4u, 11u}) {
                for (const CoreDefinition& core : rules) {
                    expectKernelsAgree(f, eps, minPts, core, "skeleton");
                    if (HasFatalFailure()) return;
                }
            }
        }
        // Lattice clouds: points on cell boundaries, exactly eps apart, and coincident ones.
        for (double lattice : {0.0, 2.0, 6.0}) {
            test::makeBoxCloud(4000, 120.0, lattice, seed, f.cloud);
            for (float eps : {2.0f, 6.0f}) {
                expectKernelsAgree(f, eps, 4, {CoreRule::kAtLeast, true}, "box");
                if (HasFatalFailure()) return;
                auto r = f.dbscan.process(f.cloud, withKernel(eps, 4, {CoreRule::kAtLeast, true},
                                                              Kernel::kVector), f.labels);
                clustered += (r && r->clusterCount > 1 && r->noisePoints > 0) ? 1 : 0;
            }
        }
    }
    EXPECT_GT(clustered, 6);  // the box clouds were neither all noise nor one cluster
}

TEST(DbscanKernels, VectorEqualsBruteForceOnBorderTies) {
    // Border points within eps of cores of two clusters: the lower seed's cluster takes them,
    // whatever order the vector kernel reaches them in.
    DbscanFixture f(400);
    for (std::uint64_t seed : {21u, 22u, 23u, 24u}) {
        test::makeBoxCloud(300, 60.0, 1.5, seed, f.cloud);
        for (std::uint32_t minPts : {3u, 5u, 8u}) {
            auto r = f.dbscan.process(f.cloud, withKernel(2.5f, minPts, {CoreRule::kAtLeast, true},
                                                          Kernel::kVector), f.labels);
            ASSERT_TRUE(r);
            std::uint32_t clusters = 0;
            const auto ref = test::bruteDbscan(f.cloud, 2.5f, minPts, {CoreRule::kAtLeast, true}, &clusters);
            ASSERT_EQ(r->clusterCount, clusters);
            for (std::size_t i = 0; i < f.cloud.size(); ++i) ASSERT_EQ(f.labels[i], ref[i]) << i;
        }
    }
}

TEST(DbscanKernels, VectorEqualsScalarOnCloudsSmallerThanTheLastOne) {
    // The vector kernel's lanes read up to three slots past a run's end, into the next cells
    // and past the last point, where the grid's arrays still hold the previous, larger cloud's
    // points (here the same points: within eps of the new ones). Prefixes of one cloud, every
    // size modulo 4, each after the whole cloud.
    DbscanFixture f(3000);
    test::makeSkeletonCloud({.points = 2500, .branches = 6, .seed = 12}, f.cloud);
    std::vector<float> x(f.cloud.x(), f.cloud.x() + f.cloud.size());
    std::vector<float> y(f.cloud.y(), f.cloud.y() + f.cloud.size());
    std::vector<float> z(f.cloud.z(), f.cloud.z() + f.cloud.size());
    for (std::size_t size : {2499u, 2498u, 2497u, 2496u, 1201u, 1202u, 1203u, 1204u, 7u, 5u}) {
        f.cloud.clear();
        for (std::size_t i = 0; i < x.size(); ++i) f.cloud.push(x[i], y[i], z[i], 0);
        ASSERT_TRUE(f.dbscan.process(f.cloud, withKernel(6.0f, 4, {}, Kernel::kVector), f.labels));
        f.cloud.clear();
        for (std::size_t i = 0; i < size; ++i) f.cloud.push(x[i], y[i], z[i], 0);
        expectKernelsAgree(f, 6.0f, 4, {}, "prefix");
        if (HasFatalFailure()) return;
    }
}

TEST(DbscanKernels, VectorIgnoresTheLastCloudsPointsPastTheEnd) {
    // Five core points near the upper x face of one cell, and one point r in the next cell,
    // 7.1 mm from the nearest of them (eps 6): r is noise. Before it, a cloud with three more
    // points between them (within eps of both): the grid's arrays keep them just past the new
    // cloud's last slot, where the five points' lanes read. Taken as neighbours, they would
    // pull r into the cluster.
    DbscanFixture f(16);
    const auto fill = [&](bool between) {
        f.cloud.clear();
        for (int k = 0; k < 5; ++k) f.cloud.push(10.5f + 0.5f * static_cast<float>(k), 0.5f, 0.5f, 0);
        if (between) {
            for (int k = 0; k < 3; ++k) f.cloud.push(14.0f + 0.5f * static_cast<float>(k), 0.5f, 0.5f, 0);
        }
        f.cloud.push(19.6f, 0.5f, 0.5f, 0);
    };
    const auto params = withKernel(6.0f, 4, {}, Kernel::kVector);
    fill(true);
    auto r = f.dbscan.process(f.cloud, params, f.labels);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->noisePoints, 0u);
    fill(false);
    r = f.dbscan.process(f.cloud, params, f.labels);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->clusterCount, 1u);
    EXPECT_EQ(r->noisePoints, 1u);
    EXPECT_EQ(f.labels[5], kNoise);
    expectKernelsAgree(f, 6.0f, 4, {}, "after a larger cloud");
}

TEST(DbscanKernels, VectorProcessDoesNotAllocate) {
    DbscanFixture f(6000);
    test::makeSkeletonCloud({.points = 5000, .seed = 4}, f.cloud);
    const auto params = withKernel(8.0f, 5, {}, Kernel::kVector);
    ASSERT_TRUE(f.dbscan.process(f.cloud, params, f.labels));
    test::AllocationGuard guard;
    for (int frame = 0; frame < 20; ++frame) ASSERT_TRUE(f.dbscan.process(f.cloud, params, f.labels));
    EXPECT_EQ(guard.total(), 0u);
}

}  // namespace
}  // namespace pickline::clustering
