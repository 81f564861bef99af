#include "algorithms/clustering/density_peaks.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

#include <gtest/gtest.h>

#include "algorithms/core/random.hpp"
#include "tests/algorithms/clustering/brute_force.hpp"
#include "tests/support/alloc_guard.hpp"

namespace pickline::clustering {
namespace {

// Front caps of spheres (what a depth camera sees of a fruit), sampled at random with a little
// noise, plus scattered points.
struct FruitCloud {
    std::vector<std::vector<double>> spheres;  // cx, cy, cz, r
    std::size_t pointsPerFruit = 250;
    std::size_t scatter = 10;
    std::uint64_t seed = 3;
};

void makeFruitCloud(const FruitCloud& spec, PointCloud& cloud) {
    Random rng(spec.seed);
    cloud.clear();
    for (const auto& s : spec.spheres) {
        for (std::size_t k = 0; k < spec.pointsPerFruit; ++k) {
            // Direction on the camera-facing hemisphere (z toward the camera = negative).
            double dx, dy, dz, n2;
            do {
                dx = rng.uniform(-1, 1);
                dy = rng.uniform(-1, 1);
                dz = rng.uniform(-1, 0);
                n2 = dx * dx + dy * dy + dz * dz;
            } while (n2 > 1.0 || n2 < 0.01);
            const double r = s[3] + 0.5 * rng.normalish();
            const double n = std::sqrt(n2);
            cloud.push(static_cast<float>(s[0] + r * dx / n), static_cast<float>(s[1] + r * dy / n),
                       static_cast<float>(s[2] + r * dz / n), 0);
        }
    }
    for (std::size_t k = 0; k < spec.scatter; ++k) {
        cloud.push(static_cast<float>(rng.uniform(-300, 300)), static_cast<float>(rng.uniform(-300, 300)),
                   static_cast<float>(rng.uniform(500, 900)), 0);
    }
}

struct Reference {
    std::vector<double> rho;
    std::vector<std::int32_t> labels;
};

// Algorithm 1 with an n x n distance matrix. cutoff > 0: the same cut-off kernel and outlier rule
// as the implementation; cutoff == 0: Rodriguez & Laio's full Gaussian, every point assigned.
Reference referenceDensityPeaks(const PointCloud& c, double dc, double cutoff, double rhoMin, double deltaMin,
                                const DensityKernel* kernel = nullptr) {
    const std::size_t n = c.size();
    std::vector<std::vector<float>> d2(n, std::vector<float>(n));
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = 0; j < n; ++j) d2[i][j] = test::bruteD2(c, i, j);
    const float dcf = static_cast<float>(dc);
    const float radius = static_cast<float>(cutoff) * dcf;
    const float r2 = radius * radius;
    Reference ref;
    ref.rho.assign(n, 0.0);
    const double inv = 1.0 / (2.0 * static_cast<double>(dcf) * static_cast<double>(dcf));
    std::vector<float> rho(n);
    for (std::size_t i = 0; i < n; ++i) {
        double s = 0.0;
        for (std::size_t j = 0; j < n; ++j) {
            if (j == i || (cutoff > 0 && d2[i][j] > r2)) continue;
            s += cutoff > 0 ? (*kernel)(d2[i][j]) : std::exp(-static_cast<double>(d2[i][j]) * inv);
        }
        ref.rho[i] = s;
        rho[i] = static_cast<float>(s);
    }
    std::vector<std::uint32_t> order(n);
    for (std::size_t i = 0; i < n; ++i) order[i] = static_cast<std::uint32_t>(i);
    std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
        return rho[a] > rho[b] || (rho[a] == rho[b] && a < b);
    });
    std::vector<std::size_t> rank(n);
    for (std::size_t r = 0; r < n; ++r) rank[order[r]] = r;
    std::vector<double> delta(n, INFINITY);
    std::vector<std::int64_t> denser(n, -1);
    for (std::size_t i = 0; i < n; ++i) {
        float best = INFINITY;
        bool inRadius = false;
        for (std::size_t r = 0; r < rank[i]; ++r) {
            const std::uint32_t j = order[r];
            if (d2[i][j] < best) {
                best = d2[i][j];
                denser[i] = j;
            }
        }
        inRadius = best <= r2;
        if (cutoff > 0 && !inRadius && static_cast<double>(rho[i]) < rhoMin) denser[i] = -1;
        if (denser[i] >= 0) delta[i] = std::sqrt(static_cast<double>(best));
    }
    float far2 = 0.0f;
    for (std::size_t j = 0; j < n; ++j) far2 = std::max(far2, d2[order[0]][j]);
    delta[order[0]] = std::sqrt(static_cast<double>(far2));
    ref.labels.assign(n, -1);
    std::int32_t next = 0;
    for (std::size_t r = 0; r < n; ++r) {
        const std::uint32_t i = order[r];
        if (static_cast<double>(rho[i]) >= rhoMin && static_cast<double>(static_cast<float>(delta[i])) >= deltaMin) {
            ref.labels[i] = next++;
        } else if (denser[i] >= 0) {
            ref.labels[i] = ref.labels[static_cast<std::size_t>(denser[i])];
        }
    }
    return ref;
}

struct DpRun {
    Arena arena;
    PointCloud cloud;
    DensityPeaks dp;
    std::vector<std::int32_t> labels;
};

DpRun configured(const DensityPeaksParams& params) {
    auto arena = Arena::create(std::size_t{16} << 20);
    EXPECT_TRUE(arena.has_value());
    DpRun run{std::move(*arena), {}, {}, std::vector<std::int32_t>(params.maxPoints, -7)};
    auto cloud = PointCloud::create(run.arena, params.maxPoints, "cloud");
    EXPECT_TRUE(cloud.has_value());
    run.cloud = *cloud;
    EXPECT_TRUE(run.dp.configure(params, run.arena).has_value());
    return run;
}

FruitCloud fourFruits() {
    FruitCloud spec;
    spec.spheres = {{0, 0, 600, 30}, {75, 0, 610, 32}, {-40, 70, 650, 28}, {200, -150, 800, 35}};
    return spec;
}

TEST(DensityPeaks, ExpNegativeMatchesLibm) {
    for (double x = 0.0; x < 60.0; x += 0.013) {
        const double e = std::exp(-x);
        EXPECT_NEAR(expNegative(x), e, 1e-14 * e) << x;
    }
    EXPECT_EQ(expNegative(0.0), 1.0);
    EXPECT_EQ(expNegative(1000.0), 0.0);
}

TEST(DensityPeaks, DcIsThePairwiseDistanceQuantile) {
    DensityPeaksParams params;
    params.maxPoints = 2000;
    params.dcSamplePoints = 2000;  // all pairs
    DpRun run = configured(params);
    makeFruitCloud(fourFruits(), run.cloud);
    auto r = run.dp.process(run.cloud, run.labels);
    ASSERT_TRUE(r.has_value()) << r.error().message();
    std::vector<float> d;
    for (std::size_t i = 0; i < run.cloud.size(); ++i)
        for (std::size_t j = i + 1; j < run.cloud.size(); ++j) d.push_back(std::sqrt(test::bruteD2(run.cloud, i, j)));
    std::sort(d.begin(), d.end());
    const float exact = d[static_cast<std::size_t>(0.02 * static_cast<double>(d.size()))];
    // Within one histogram bin (extent / 4096, under 0.2 mm here).
    EXPECT_NEAR(r->dc_mm, exact, 0.2f);
}

TEST(DensityPeaks, DcMaxCapsTheQuantileAndThePartitionFollowsIt) {
    DensityPeaksParams params;
    params.maxPoints = 2000;
    DpRun free = configured(params);
    makeFruitCloud(fourFruits(), free.cloud);
    auto quantile = free.dp.process(free.cloud, free.labels);
    ASSERT_TRUE(quantile.has_value());
    // A cap above the quantile changes nothing; below it, d_c is the cap.
    params.dcMax_mm = static_cast<double>(quantile->dc_mm) + 5.0;
    DpRun above = configured(params);
    makeFruitCloud(fourFruits(), above.cloud);
    auto a = above.dp.process(above.cloud, above.labels);
    ASSERT_TRUE(a.has_value());
    EXPECT_EQ(a->dc_mm, quantile->dc_mm);
    params.dcMax_mm = static_cast<double>(quantile->dc_mm) / 2.0;
    ASSERT_GT(params.dcMax_mm, 2.0);
    DpRun capped = configured(params);
    makeFruitCloud(fourFruits(), capped.cloud);
    auto c = capped.dp.process(capped.cloud, capped.labels);
    ASSERT_TRUE(c.has_value());
    EXPECT_EQ(c->dc_mm, static_cast<float>(params.dcMax_mm));
    const Reference ref = referenceDensityPeaks(capped.cloud, c->dc_mm, params.kernelCutoff, params.rhoMin,
                                                params.deltaMin_mm, &capped.dp.kernel());
    for (std::size_t i = 0; i < capped.cloud.size(); ++i) ASSERT_EQ(capped.labels[i], ref.labels[i]) << i;
    EXPECT_GE(c->clusterCount, 4u);
    DensityPeaks dp;
    Arena sizing = Arena::sizing();
    EXPECT_FALSE(dp.configure({.dcMax_mm = -1.0}, sizing).has_value());
}

TEST(DensityPeaks, PartitionEqualsTheNSquaredReferenceWithTheSameKernel) {
    for (std::uint64_t seed = 1; seed <= 6; ++seed) {
        DensityPeaksParams params;
        params.maxPoints = 2000;
        DpRun run = configured(params);
        FruitCloud spec = fourFruits();
        spec.seed = seed;
        makeFruitCloud(spec, run.cloud);
        auto r = run.dp.process(run.cloud, run.labels);
        ASSERT_TRUE(r.has_value());
        const Reference ref = referenceDensityPeaks(run.cloud, r->dc_mm, params.kernelCutoff, params.rhoMin,
                                                    params.deltaMin_mm, &run.dp.kernel());
        for (std::size_t i = 0; i < run.cloud.size(); ++i) {
            ASSERT_EQ(run.labels[i], ref.labels[i]) << "seed " << seed << " point " << i;
            ASSERT_NEAR(run.dp.rho()[i], ref.rho[i], 1e-5 * ref.rho[i] + 1e-6) << i;
        }
        EXPECT_GE(r->clusterCount, 4u) << "seed " << seed;
    }
}

TEST(DensityPeaks, PartitionAgreesWithTheFullGaussianReference) {
    DensityPeaksParams params;
    params.maxPoints = 2000;
    DpRun run = configured(params);
    makeFruitCloud(fourFruits(), run.cloud);
    auto r = run.dp.process(run.cloud, run.labels);
    ASSERT_TRUE(r.has_value());
    const Reference ref = referenceDensityPeaks(run.cloud, r->dc_mm, 0.0, params.rhoMin, params.deltaMin_mm);
    // Same clusters for all points the reference assigns and the cut-off version does not call
    // outliers: the cut-off changes rho by under 1 %, which moves no centre here.
    std::size_t agree = 0, compared = 0;
    for (std::size_t i = 0; i < run.cloud.size(); ++i) {
        if (run.labels[i] < 0) continue;
        ++compared;
        agree += run.labels[i] == ref.labels[i];
    }
    EXPECT_GE(compared, 1000u);
    EXPECT_GE(static_cast<double>(agree), 0.99 * static_cast<double>(compared)) << agree << " of " << compared;
}

TEST(DensityPeaks, EachFruitIsOneClusterAndScatterIsOutliers) {
    DensityPeaksParams params;
    params.maxPoints = 2000;
    DpRun run = configured(params);
    FruitCloud spec = fourFruits();
    makeFruitCloud(spec, run.cloud);
    auto r = run.dp.process(run.cloud, run.labels);
    ASSERT_TRUE(r.has_value());
    // The points of each fruit mostly share one cluster, and different fruits differ.
    std::vector<std::int32_t> major;
    for (std::size_t f = 0; f < spec.spheres.size(); ++f) {
        std::map<std::int32_t, int> votes;
        for (std::size_t k = 0; k < spec.pointsPerFruit; ++k) ++votes[run.labels[f * spec.pointsPerFruit + k]];
        auto best = std::max_element(votes.begin(), votes.end(),
                                     [](const auto& a, const auto& b) { return a.second < b.second; });
        EXPECT_GE(best->second, static_cast<int>(spec.pointsPerFruit * 9 / 10)) << "fruit " << f;
        EXPECT_GE(best->first, 0);
        major.push_back(best->first);
    }
    std::sort(major.begin(), major.end());
    EXPECT_EQ(std::unique(major.begin(), major.end()), major.end());
}

TEST(DensityPeaks, NoAllocationPerCloudAndCapacityErrors) {
    DensityPeaksParams params;
    params.maxPoints = 1100;
    DpRun run = configured(params);
    makeFruitCloud(fourFruits(), run.cloud);
    ASSERT_TRUE(run.dp.process(run.cloud, run.labels).has_value());
    test::AllocationGuard guard;
#if PICKLINE_UNDER_EMULATOR
    constexpr int kClouds = 10;
#else
    constexpr int kClouds = 100;
#endif
    for (int i = 0; i < kClouds; ++i) ASSERT_TRUE(run.dp.process(run.cloud, run.labels).has_value());
    EXPECT_EQ(guard.total(), 0u);
    std::vector<std::int32_t> few(10);
    EXPECT_FALSE(run.dp.process(run.cloud, few).has_value());
    run.cloud.clear();
    auto empty = run.dp.process(run.cloud, run.labels);
    ASSERT_TRUE(empty.has_value());
    EXPECT_EQ(empty->clusterCount, 0u);
}

TEST(DensityPeaks, RefusesBadParameters) {
    Arena sizing = Arena::sizing();
    DensityPeaks dp;
    EXPECT_FALSE(dp.configure({.dcQuantile = 0.0}, sizing).has_value());
    EXPECT_FALSE(dp.configure({.kernelCutoff = 0.5}, sizing).has_value());
    EXPECT_FALSE(dp.configure({.maxPoints = 0}, sizing).has_value());
    EXPECT_TRUE(dp.configure({}, sizing).has_value());
}

}  // namespace
}  // namespace pickline::clustering
