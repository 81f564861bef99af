#include "algorithms/clustering/euclidean_clustering.hpp"

#include <vector>

#include <gtest/gtest.h>

#include "algorithms/clustering/squared_distance.hpp"
#include "tests/algorithms/clustering/fruit_cloud.hpp"
#include "tests/support/alloc_guard.hpp"

namespace pickline::clustering {
namespace {

struct EuclideanFixture {
    Arena arena = std::move(*Arena::create(16u << 20));
    PointCloud cloud;
    EuclideanClustering clustering;
    std::vector<std::int32_t> labels;
    explicit EuclideanFixture(std::size_t capacity) : labels(capacity) {
        cloud = *PointCloud::create(arena, capacity, "cloud");
        EXPECT_TRUE(clustering.configure(capacity, arena));
    }
};

// Brute force: flood fill over all pairs with d2 < tol^2, clusters numbered by lowest index,
// components outside [minSize, maxSize] noise.
std::vector<std::int32_t> bruteClusters(const PointCloud& c, float tol, std::uint32_t minSize,
                                        std::uint32_t maxSize, std::uint32_t* clusters) {
    const std::size_t n = c.size();
    std::vector<std::int32_t> label(n, -2);
    std::vector<std::uint32_t> members;
    std::int32_t next = 0;
    for (std::size_t s = 0; s < n; ++s) {
        if (label[s] != -2) continue;
        members.assign(1, static_cast<std::uint32_t>(s));
        label[s] = next;
        for (std::size_t h = 0; h < members.size(); ++h) {
            const std::uint32_t p = members[h];
            for (std::size_t q = 0; q < n; ++q) {
                if (label[q] != -2) continue;
                if (squaredDistance(c.x()[p], c.y()[p], c.z()[p], c.x()[q], c.y()[q], c.z()[q]) < tol * tol) {
                    label[q] = next;
                    members.push_back(static_cast<std::uint32_t>(q));
                }
            }
        }
        if (members.size() < minSize || members.size() > maxSize) {
            for (std::uint32_t m : members) label[m] = kNoise;
        } else {
            ++next;
        }
    }
    *clusters = static_cast<std::uint32_t>(next);
    return label;
}

TEST(EuclideanClustering, EqualsBruteForceReference) {
    EuclideanFixture f(20000);
    for (std::uint64_t seed : {1u, 2u, 3u}) {
        test::makeFruitCloud({.fruits = 6, .seed = seed}, f.cloud);
        for (float tol : {2.5f, 4.0f, 9.0f}) {
            for (std::uint32_t minSize : {1u, 30u}) {
                const std::uint32_t maxSize = minSize == 1 ? 0xFFFFFFFFu : 3000u;
                auto r = f.clustering.process(f.cloud, {tol, minSize, maxSize}, f.labels);
                ASSERT_TRUE(r) << r.error().message();
                std::uint32_t clusters = 0;
                const auto ref = bruteClusters(f.cloud, tol, minSize, maxSize, &clusters);
                ASSERT_EQ(r->clusterCount, clusters) << "seed " << seed << " tol " << tol;
                for (std::size_t i = 0; i < f.cloud.size(); ++i) {
                    ASSERT_EQ(f.labels[i], ref[i]) << "seed " << seed << " tol " << tol << " point " << i;
                }
            }
        }
    }
}

TEST(EuclideanClustering, VectorKernelEqualsScalarKernel) {
    EuclideanFixture f(20000);
    int split = 0;
    for (std::uint64_t seed : {4u, 5u, 6u}) {
        test::makeFruitCloud({.fruits = 10, .seed = seed}, f.cloud);
        for (float tol : {1.5f, 4.0f, 9.0f}) {
            for (std::uint32_t minSize : {1u, 30u}) {
                EuclideanClusteringParams params{tol, minSize, minSize == 1 ? 0xFFFFFFFFu : 3000u};
                params.kernel = Kernel::kVector;
                auto v = f.clustering.process(f.cloud, params, f.labels);
                ASSERT_TRUE(v);
                const std::vector<std::int32_t> vectorLabels(
                    f.labels.begin(), f.labels.begin() + static_cast<std::ptrdiff_t>(f.cloud.size()));
                params.kernel = Kernel::kScalar;
                auto s = f.clustering.process(f.cloud, params, f.labels);
                ASSERT_TRUE(s);
                EXPECT_EQ(v->clusterCount, s->clusterCount);
                EXPECT_EQ(v->components, s->components);
                EXPECT_EQ(v->noisePoints, s->noisePoints);
                for (std::size_t i = 0; i < f.cloud.size(); ++i) {
                    ASSERT_EQ(vectorLabels[i], f.labels[i]) << "seed " << seed << " tol " << tol << " point " << i;
                }
                split += v->clusterCount > 5 ? 1 : 0;
            }
        }
    }
    EXPECT_GT(split, 6);  // the clouds did fall into several clusters
}

// Points exactly the tolerance apart are not neighbours (PCL's strict rule); just below, they are.
TEST(EuclideanClustering, ToleranceIsStrict) {
    EuclideanFixture f(8);
    f.cloud.push(0.0f, 0.0f, 800.0f, 0);
    f.cloud.push(4.0f, 0.0f, 800.0f, 0);
    f.cloud.push(7.99f, 0.0f, 800.0f, 0);
    auto r = f.clustering.process(f.cloud, {4.0f, 1, 0xFFFFFFFFu}, f.labels);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->clusterCount, 2u);
    EXPECT_NE(f.labels[0], f.labels[1]);
    EXPECT_EQ(f.labels[1], f.labels[2]);
}

TEST(EuclideanClustering, SmallAndLargeComponentsAreNoise) {
    EuclideanFixture f(64);
    for (int i = 0; i < 10; ++i) f.cloud.push(static_cast<float>(i), 0.0f, 800.0f, 0);      // 10 points
    for (int i = 0; i < 3; ++i) f.cloud.push(100.0f + static_cast<float>(i), 0.0f, 800.0f, 0);  // 3
    for (int i = 0; i < 30; ++i) f.cloud.push(static_cast<float>(i), 50.0f, 800.0f, 0);     // 30
    auto r = f.clustering.process(f.cloud, {1.5f, 5, 20}, f.labels);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->clusterCount, 1u);
    EXPECT_EQ(r->components, 3u);
    EXPECT_EQ(r->droppedSmall, 1u);
    EXPECT_EQ(r->droppedLarge, 1u);
    EXPECT_EQ(r->noisePoints, 33u);
    EXPECT_EQ(f.labels[0], 0);
    EXPECT_EQ(f.labels[10], kNoise);
    EXPECT_EQ(f.labels[13], kNoise);
}

TEST(EuclideanClustering, RejectsBadInput) {
    EuclideanFixture f(4);
    f.cloud.push(0.0f, 0.0f, 800.0f, 0);
    EXPECT_FALSE(f.clustering.process(f.cloud, {0.0f, 1, 10}, f.labels));
    EXPECT_FALSE(f.clustering.process(f.cloud, {4.0f, 11, 10}, f.labels));
    std::vector<std::int32_t> none;
    EXPECT_FALSE(f.clustering.process(f.cloud, {4.0f, 1, 10}, none));
    f.cloud.push(std::nanf(""), 0.0f, 800.0f, 0);
    EXPECT_FALSE(f.clustering.process(f.cloud, {4.0f, 1, 10}, f.labels));
    EXPECT_TRUE(f.clustering.process(PointCloud{}, {4.0f, 1, 10}, f.labels));
}

TEST(EuclideanClustering, NoAllocationPerCall) {
    EuclideanFixture f(20000);
    test::makeFruitCloud({.fruits = 8, .seed = 9}, f.cloud);
    ASSERT_TRUE(f.clustering.process(f.cloud, {4.0f, 50, 0xFFFFFFFFu}, f.labels));
    test::AllocationGuard guard;
    std::uint32_t clusters = 0;
    for (int frame = 0; frame < 20; ++frame) {
        auto r = f.clustering.process(f.cloud, {4.0f, 50, 0xFFFFFFFFu}, f.labels);
        ASSERT_TRUE(r);
        clusters = r->clusterCount;
    }
    EXPECT_EQ(guard.total(), 0u);
    EXPECT_GE(clusters, 8u);
}

}  // namespace
}  // namespace pickline::clustering
