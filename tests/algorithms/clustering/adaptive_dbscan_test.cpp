#include "algorithms/clustering/adaptive_dbscan.hpp"

#include <cmath>
#include <cstring>
#include <vector>

#include <gtest/gtest.h>

#include "tests/algorithms/clustering/brute_force.hpp"
#include "tests/algorithms/clustering/skeleton_cloud.hpp"
#include "tests/support/alloc_guard.hpp"

namespace pickline::clustering {
namespace {

struct AdaptiveFixture {
    Arena arena = std::move(*Arena::create(64u << 20));
    PointCloud cloud;
    AdaptiveDbscan adaptive;
    std::vector<std::int32_t> labels;
    explicit AdaptiveFixture(AdaptiveDbscanParams params) : labels(params.maxPoints) {
        cloud = *PointCloud::create(arena, params.maxPoints, "cloud");
        EXPECT_TRUE(adaptive.configure(params, arena));
    }
};

struct ReferenceRow {
    double eps;
    std::uint32_t minPts;
    std::uint32_t clusters;
};

// The paper's steps written out with the n x n matrix (eq. 4, steps 1-3, eq. 5).
std::vector<ReferenceRow> referenceTable(const PointCloud& c, std::uint32_t maxK,
                                         CoreDefinition core) {
    const auto rows = test::bruteSortedDistances(c);
    const std::size_t n = c.size();
    const std::uint32_t kEff = static_cast<std::uint32_t>(std::min<std::size_t>(maxK, n - 1));
    std::vector<ReferenceRow> table;
    for (std::uint32_t k = 1; k <= kEff; ++k) {
        double sum = 0.0;
        for (std::size_t i = 0; i < n; ++i) sum += static_cast<double>(std::sqrt(rows[i][k - 1]));
        const double eps = sum / static_cast<double>(n);
        const auto epsF = static_cast<float>(eps);
        std::uint64_t count = 0;
        for (std::size_t i = 0; i < n; ++i) {
            count += core.countSelf ? 1 : 0;
            for (float d2 : rows[i]) count += d2 <= epsF * epsF ? 1 : 0;
        }
        const auto minPts = static_cast<std::uint32_t>(std::llround(static_cast<double>(count) / static_cast<double>(n)));
        std::uint32_t clusters = 0;
        test::bruteDbscan(c, epsF, minPts, core, &clusters);
        table.push_back({eps, minPts, clusters});
    }
    return table;
}

// First run of `length` equal non-zero counts; its last K. 0 when none.
std::uint32_t referenceChoice(const std::vector<ReferenceRow>& t, std::uint32_t length) {
    for (std::size_t start = 0; start + length <= t.size(); ++start) {
        bool same = t[start].clusters > 0;
        for (std::size_t j = start; same && j < start + length; ++j) same = t[j].clusters == t[start].clusters;
        if (!same) continue;
        std::size_t end = start + length - 1;
        while (end + 1 < t.size() && t[end + 1].clusters == t[start].clusters) ++end;
        return static_cast<std::uint32_t>(end + 1);
    }
    return 0;
}

TEST(AdaptiveDbscan, TableAndChoiceEqualTheBruteForcePaperSteps) {
    for (std::uint64_t seed : {21u, 22u, 23u}) {
        AdaptiveDbscanParams params;
        params.maxPoints = 1000;
        params.maxK = 70;
        params.evaluateAllK = true;
        AdaptiveFixture f(params);
        test::makeSkeletonCloud({.points = 600, .branches = 5, .seed = seed}, f.cloud);
        auto r = f.adaptive.process(f.cloud, f.labels);
        ASSERT_TRUE(r) << r.error().message();
        const auto ref = referenceTable(f.cloud, params.maxK, params.core);
        ASSERT_EQ(r->evaluatedK, ref.size());
        for (std::size_t k = 0; k < ref.size(); ++k) {
            ASSERT_EQ(r->table[k].eps_mm, ref[k].eps) << "K " << k + 1;  // bit-identical
            ASSERT_EQ(r->table[k].minPts, ref[k].minPts) << "K " << k + 1;
            ASSERT_EQ(r->table[k].clusterCount, ref[k].clusters) << "K " << k + 1;
        }
        const std::uint32_t chosen = referenceChoice(ref, params.stableRunLength);
        ASSERT_GT(chosen, 0u);
        EXPECT_EQ(r->status, AdaptiveStatus::kStable);
        EXPECT_EQ(r->chosenK, chosen);
        EXPECT_EQ(r->eps_mm, ref[chosen - 1].eps);
        EXPECT_EQ(r->minPts, ref[chosen - 1].minPts);
        EXPECT_EQ(r->clusterCount, ref[chosen - 1].clusters);
        const auto labels = test::bruteDbscan(f.cloud, static_cast<float>(r->eps_mm), r->minPts, params.core);
        for (std::size_t i = 0; i < f.cloud.size(); ++i) ASSERT_EQ(f.labels[i], labels[i]) << i;
    }
}

TEST(AdaptiveDbscan, StoppingAfterTheRunGivesTheSameChoice) {
    AdaptiveDbscanParams params;
    params.maxPoints = 1000;
    params.evaluateAllK = true;
    AdaptiveFixture all(params);
    params.evaluateAllK = false;
    AdaptiveFixture early(params);
    test::makeSkeletonCloud({.points = 800, .seed = 31}, all.cloud);
    test::makeSkeletonCloud({.points = 800, .seed = 31}, early.cloud);
    auto a = all.adaptive.process(all.cloud, all.labels);
    auto e = early.adaptive.process(early.cloud, early.labels);
    ASSERT_TRUE(a);
    ASSERT_TRUE(e);
    EXPECT_EQ(a->evaluatedK, 100u);
    EXPECT_LE(e->evaluatedK, 100u);
    EXPECT_EQ(a->chosenK, e->chosenK);
    EXPECT_EQ(a->clusterCount, e->clusterCount);
    EXPECT_EQ(all.labels, early.labels);
    EXPECT_GE(e->runLastK - e->runFirstK + 1, params.stableRunLength);
}

// Short first lists, made again maxK long when the loop passes them, give the table, choice and
// labels of lists maxK long from the start, whether the loop stops inside the first lists or not.
TEST(AdaptiveDbscan, ShortFirstListsGiveTheResultOfFullLists) {
    for (const bool all : {false, true}) {
        for (std::uint64_t seed : {41u, 42u, 43u}) {
            AdaptiveDbscanParams params;
            params.maxPoints = 1000;
            params.evaluateAllK = all;
            params.firstListLength = 0;
            AdaptiveFixture full(params);
            params.firstListLength = 12;
            AdaptiveFixture staged(params);
            test::makeSkeletonCloud({.points = 500, .branches = 4, .seed = seed}, full.cloud);
            test::makeSkeletonCloud({.points = 500, .branches = 4, .seed = seed}, staged.cloud);
            auto f = full.adaptive.process(full.cloud, full.labels);
            auto s = staged.adaptive.process(staged.cloud, staged.labels);
            ASSERT_TRUE(f && s);
            if (all) {
                ASSERT_GT(s->evaluatedK, params.firstListLength);  // the lists were made again
            }
            ASSERT_EQ(f->evaluatedK, s->evaluatedK);
            for (std::uint32_t k = 0; k < f->evaluatedK; ++k) {
                ASSERT_EQ(f->table[k].eps_mm, s->table[k].eps_mm) << "K " << k + 1;
                ASSERT_EQ(f->table[k].meanNeighbours, s->table[k].meanNeighbours) << "K " << k + 1;
                ASSERT_EQ(f->table[k].clusterCount, s->table[k].clusterCount) << "K " << k + 1;
                ASSERT_EQ(f->table[k].corePoints, s->table[k].corePoints) << "K " << k + 1;
            }
            EXPECT_EQ(f->status, s->status);
            EXPECT_EQ(f->chosenK, s->chosenK);
            EXPECT_EQ(full.labels, staged.labels);
        }
    }
}

TEST(AdaptiveDbscan, SeparatedBranchesGiveOneClusterEach) {
    AdaptiveDbscanParams params;
    params.maxPoints = 2000;
    AdaptiveFixture f(params);
    Random rng(7);
    for (int b = 0; b < 4; ++b) {
        for (int i = 0; i < 200; ++i) {
            const Eigen::Vector3d n = test::draw3([&] { return rng.normalish(); });
            f.cloud.push(static_cast<float>(b * 300 + n.x() * 0.5), static_cast<float>(-2.7 * i + n.y() * 0.5),
                         static_cast<float>(900.0 + 0.5 * n.z()), 0);
        }
    }
    auto r = f.adaptive.process(f.cloud, f.labels);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, AdaptiveStatus::kStable);
    EXPECT_EQ(r->clusterCount, 4u);
    for (int b = 0; b < 4; ++b) {
        const std::int32_t id = f.labels[static_cast<std::size_t>(b * 200 + 100)];
        EXPECT_EQ(id, b);  // ids in seed order
    }
}

TEST(AdaptiveDbscan, TooFewPointsAndNoStableRunAreReported) {
    AdaptiveDbscanParams params;
    params.maxPoints = 64;
    params.stableRunLength = 50;  // longer than the K range can give
    AdaptiveFixture f(params);
    f.cloud.push(0, 0, 900, 0);
    auto one = f.adaptive.process(f.cloud, f.labels);
    ASSERT_TRUE(one);
    EXPECT_EQ(one->status, AdaptiveStatus::kTooFewPoints);
    EXPECT_EQ(f.labels[0], kNoise);
    test::makeSkeletonCloud({.points = 40, .branches = 2, .outlierFraction = 0.0, .seed = 3}, f.cloud);
    auto r = f.adaptive.process(f.cloud, f.labels);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, AdaptiveStatus::kNoStableRun);
    EXPECT_EQ(r->evaluatedK, 39u);  // K up to n - 1
    EXPECT_GT(r->chosenK, 0u);
    // The fallback is the longest run, at its last K.
    std::uint32_t longest = 0, run = 0;
    for (std::uint32_t k = 0; k < r->evaluatedK; ++k) {
        run = (k > 0 && r->table[k].clusterCount == r->table[k - 1].clusterCount) ? run + 1 : 1;
        if (r->table[k].clusterCount > 0 && run > longest) longest = run;
    }
    EXPECT_EQ(r->chosenK - r->runFirstK + 1, longest);
    const auto labels = test::bruteDbscan(f.cloud, static_cast<float>(r->eps_mm), r->minPts, params.core);
    for (std::size_t i = 0; i < f.cloud.size(); ++i) EXPECT_EQ(f.labels[i], labels[i]);
}

TEST(AdaptiveDbscan, RejectsBadConfiguration) {
    Arena arena = Arena::sizing();
    AdaptiveDbscan a;
    EXPECT_FALSE(a.configure({.maxK = 0}, arena));
    EXPECT_FALSE(a.configure({.stableRunLength = 0}, arena));
    EXPECT_FALSE(a.configure({.knnCellSize_mm = 0.0f}, arena));
    EXPECT_FALSE(a.configure({.maxPoints = 0}, arena));
    EXPECT_TRUE(a.configure({}, arena));
}

TEST(AdaptiveDbscan, ProcessDoesNotAllocate) {
    AdaptiveDbscanParams params;
    params.maxPoints = 1000;
    AdaptiveFixture f(params);
    test::makeSkeletonCloud({.points = 800, .seed = 41}, f.cloud);
    ASSERT_TRUE(f.adaptive.process(f.cloud, f.labels));
    test::AllocationGuard guard;
    for (int frame = 0; frame < 5; ++frame) {
        ASSERT_TRUE(f.adaptive.process(f.cloud, f.labels));
    }
    EXPECT_EQ(guard.total(), 0u);
}

constexpr std::uint32_t kGoldenK = 69;
constexpr std::uint64_t kGoldenEpsBits = 0x405f7f29dcc28f5cull;  // 0x1.f7f29dcc28f5cp+6 mm
constexpr std::uint32_t kGoldenMinPts = 71;
constexpr std::uint32_t kGoldenClusters = 8;
constexpr std::uint32_t kGoldenEvaluated = 70;
constexpr std::uint64_t kGoldenEpsSumBits = 0x40b108a786be01edull;  // 0x1.108a786be01edp+12
constexpr std::uint64_t kGoldenLabelHash = 0x4a9faf2e394126e9ull;

std::uint64_t bitsOf(double v) {
    std::uint64_t b;
    std::memcpy(&b, &v, sizeof b);
    return b;
}

// Golden values computed on x86_64; the aarch64 build under qemu must reproduce them bit for bit.
TEST(AdaptiveDbscan, GoldenResultIsTheSameOnEveryMachine) {
    AdaptiveDbscanParams params;
    params.maxPoints = 1000;
    AdaptiveFixture f(params);
    test::makeSkeletonCloud({.points = 800, .seed = 2024}, f.cloud);
    auto r = f.adaptive.process(f.cloud, f.labels);
    ASSERT_TRUE(r);
    std::uint64_t labelHash = 1469598103934665603ull;
    for (std::size_t i = 0; i < f.cloud.size(); ++i) {
        labelHash = (labelHash ^ static_cast<std::uint32_t>(f.labels[i])) * 1099511628211ull;
    }
    double epsSum = 0.0;
    for (const auto& row : r->table) epsSum += row.eps_mm;
    RecordProperty("chosenK", static_cast<int>(r->chosenK));
    std::printf("golden: K %u eps %a bits %llx minPts %u clusters %u evaluated %u epsSum %a labels %llx\n",
                r->chosenK, r->eps_mm, static_cast<unsigned long long>(bitsOf(r->eps_mm)), r->minPts,
                r->clusterCount, r->evaluatedK, epsSum, static_cast<unsigned long long>(labelHash));
    EXPECT_EQ(r->status, AdaptiveStatus::kStable);
    EXPECT_EQ(r->chosenK, kGoldenK);
    EXPECT_EQ(bitsOf(r->eps_mm), kGoldenEpsBits);
    EXPECT_EQ(r->minPts, kGoldenMinPts);
    EXPECT_EQ(r->clusterCount, kGoldenClusters);
    EXPECT_EQ(r->evaluatedK, kGoldenEvaluated);
    EXPECT_EQ(bitsOf(epsSum), kGoldenEpsSumBits);
    EXPECT_EQ(labelHash, kGoldenLabelHash);
}

}  // namespace
}  // namespace pickline::clustering
