#include "algorithms/clustering/dbscan.hpp"

#include <vector>

#include <gtest/gtest.h>

#include "tests/algorithms/clustering/brute_force.hpp"
#include "tests/algorithms/clustering/skeleton_cloud.hpp"
#include "tests/support/alloc_guard.hpp"

namespace pickline::clustering {
namespace {

struct Fixture {
    Arena arena = std::move(*Arena::create(16u << 20));
    PointCloud cloud;
    Dbscan dbscan;
    std::vector<std::int32_t> labels;
    explicit Fixture(std::size_t capacity) : labels(capacity) {
        cloud = *PointCloud::create(arena, capacity, "cloud");
        EXPECT_TRUE(dbscan.configure(capacity, arena));
    }
};

TEST(Dbscan, PartitionsEqualBruteForceReference) {
    Fixture f(3000);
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
    Fixture f(8);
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
    Fixture f(16);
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
    Fixture f(4);
    f.cloud.push(0, 0, 900, 0);
    EXPECT_FALSE(f.dbscan.process(f.cloud, {0.0f, 2, {}}, f.labels));
    std::vector<std::int32_t> few;
    EXPECT_FALSE(f.dbscan.process(f.cloud, {1.0f, 2, {}}, few));
}

TEST(Dbscan, ProcessDoesNotAllocate) {
    Fixture f(6000);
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
