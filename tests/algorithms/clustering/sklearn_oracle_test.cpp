// Host-only oracle: partitions of Dbscan against sklearn.cluster.DBSCAN on generated clouds.
// sklearn's convention is count including the sample itself, core when count >= min_samples,
// which is CoreRule::kAtLeast with countSelf. Skips when /usr/bin/python3 has no sklearn
// (tools/setup/install-deps.sh host installs python3-sklearn).
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "algorithms/clustering/dbscan.hpp"
#include "tests/algorithms/clustering/skeleton_cloud.hpp"

namespace pickline::clustering {
namespace {

#ifdef PICKLINE_HOST_ORACLE
bool haveSklearn() {
    return std::system("/usr/bin/python3 -c 'import sklearn.cluster' >/dev/null 2>&1") == 0;
}

std::vector<int> sklearnLabels(const PointCloud& c, float eps, std::uint32_t minPts,
                               const std::string& stem) {
    const std::string in = stem + ".xyz";
    const std::string out = stem + ".labels";
    {
        std::FILE* f = std::fopen(in.c_str(), "w");
        for (std::size_t i = 0; i < c.size(); ++i) {
            // %.9g round-trips float32 exactly.
            std::fprintf(f, "%.9g %.9g %.9g\n", static_cast<double>(c.x()[i]),
                         static_cast<double>(c.y()[i]), static_cast<double>(c.z()[i]));
        }
        std::fclose(f);
    }
    char eps_text[64];
    std::snprintf(eps_text, sizeof eps_text, "%.9g", static_cast<double>(eps));
    const std::string cmd =
        "/usr/bin/python3 -c \"import numpy as np, sys; from sklearn.cluster import DBSCAN; "
        "p = np.loadtxt('" + in + "', dtype=np.float32).reshape(-1, 3); "
        "l = DBSCAN(eps=" + eps_text + ", min_samples=" + std::to_string(minPts) +
        ", algorithm='brute').fit(p).labels_; np.savetxt('" + out + "', l, fmt='%d')\"";
    std::vector<int> labels;
    if (std::system(cmd.c_str()) != 0) return labels;
    std::ifstream f(out);
    int v;
    while (f >> v) labels.push_back(v);
    std::remove(in.c_str());
    std::remove(out.c_str());
    return labels;
}
#endif

TEST(DbscanSklearnOracle, PartitionsEqualSklearn) {
#ifndef PICKLINE_HOST_ORACLE
    GTEST_SKIP() << "host-only oracle (cross build)";
#else
    if (!haveSklearn()) GTEST_SKIP() << "python3-sklearn is not installed for /usr/bin/python3";
    auto arena = Arena::create(8u << 20);
    ASSERT_TRUE(arena);
    auto cloud = PointCloud::create(*arena, 2000, "cloud");
    ASSERT_TRUE(cloud);
    Dbscan dbscan;
    ASSERT_TRUE(dbscan.configure(2000, *arena));
    std::vector<std::int32_t> labels(2000);
    const std::string stem = ::testing::TempDir() + "pickline_sklearn_oracle";
    struct Case { std::uint64_t seed; float eps; std::uint32_t minPts; };
    for (const Case c : {Case{1, 4.0f, 4}, Case{2, 6.5f, 4}, Case{3, 9.0f, 6}}) {
        test::makeSkeletonCloud({.points = 1500, .branches = 7, .seed = c.seed}, *cloud);
        auto r = dbscan.process(*cloud, {c.eps, c.minPts, {CoreRule::kAtLeast, true}}, labels);
        ASSERT_TRUE(r);
        const auto expected = sklearnLabels(*cloud, c.eps, c.minPts, stem);
        ASSERT_EQ(expected.size(), cloud->size()) << "sklearn run failed";
        for (std::size_t i = 0; i < cloud->size(); ++i) {
            ASSERT_EQ(labels[i], expected[i]) << "seed " << c.seed << " point " << i;
        }
        EXPECT_GT(r->clusterCount, 1u);
    }
#endif
}

}  // namespace
}  // namespace pickline::clustering
