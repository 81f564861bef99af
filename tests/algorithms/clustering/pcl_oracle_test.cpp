// Euclidean clustering against PCL's EuclideanClusterExtraction (k-d tree radius search) at the
// same tolerance and size limits: the same partition of the same clouds. PCL is a test oracle only.
#include "algorithms/clustering/euclidean_clustering.hpp"

#include <algorithm>
#include <vector>

#include <gtest/gtest.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

#include "tests/algorithms/clustering/fruit_cloud.hpp"
#include "tests/algorithms/clustering/skeleton_cloud.hpp"

namespace pickline::clustering {
namespace {

using Partition = std::vector<std::vector<std::uint32_t>>;

// Clusters as sorted member lists, the clusters sorted by their first member.
Partition canonical(Partition p) {
    for (auto& c : p) std::sort(c.begin(), c.end());
    std::sort(p.begin(), p.end());
    return p;
}

Partition pclPartition(const PointCloud& cloud, float tolerance, std::uint32_t minSize,
                       std::uint32_t maxSize) {
    pcl::PointCloud<pcl::PointXYZ>::Ptr points(new pcl::PointCloud<pcl::PointXYZ>);
    for (std::size_t i = 0; i < cloud.size(); ++i) points->push_back({cloud.x()[i], cloud.y()[i], cloud.z()[i]});
    pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
    tree->setInputCloud(points);
    pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
    ec.setClusterTolerance(tolerance);
    ec.setMinClusterSize(static_cast<pcl::uindex_t>(minSize));
    ec.setMaxClusterSize(static_cast<pcl::uindex_t>(std::min<std::uint32_t>(maxSize, 0x7FFFFFFFu)));
    ec.setSearchMethod(tree);
    ec.setInputCloud(points);
    std::vector<pcl::PointIndices> found;
    ec.extract(found);
    Partition out;
    for (const auto& c : found) {
        out.emplace_back();
        for (auto i : c.indices) out.back().push_back(static_cast<std::uint32_t>(i));
    }
    return canonical(out);
}

Partition ourPartition(const PointCloud& cloud, float tolerance, std::uint32_t minSize,
                       std::uint32_t maxSize) {
    Arena arena = std::move(*Arena::create(32u << 20));
    EuclideanClustering clustering;
    EXPECT_TRUE(clustering.configure(cloud.size() + 1, arena));
    std::vector<std::int32_t> labels(cloud.size());
    auto r = clustering.process(cloud, {tolerance, minSize, maxSize}, labels);
    EXPECT_TRUE(r);
    Partition out(r ? r->clusterCount : 0);
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        if (labels[i] >= 0) out[static_cast<std::size_t>(labels[i])].push_back(static_cast<std::uint32_t>(i));
    }
    return canonical(out);
}

TEST(EuclideanClusteringPcl, SamePartitionOnFruitClouds) {
    Arena arena = std::move(*Arena::create(8u << 20));
    PointCloud cloud = *PointCloud::create(arena, 40000, "cloud");
    for (std::uint64_t seed = 1; seed <= 6; ++seed) {
        test::makeFruitCloud({.fruits = 10, .noise_mm = 0.6 + 0.3 * static_cast<double>(seed), .seed = seed}, cloud);
        for (float tol : {3.0f, 4.0f, 6.0f}) {
            for (std::uint32_t minSize : {1u, 50u}) {
                const Partition expected = pclPartition(cloud, tol, minSize, 0x7FFFFFFFu);
                const Partition got = ourPartition(cloud, tol, minSize, 0x7FFFFFFFu);
                ASSERT_EQ(got.size(), expected.size()) << "seed " << seed << " tol " << tol;
                EXPECT_TRUE(got == expected) << "seed " << seed << " tol " << tol << " min " << minSize;
            }
        }
    }
}

TEST(EuclideanClusteringPcl, SamePartitionOnSkeletonCloudsWithSizeLimits) {
    Arena arena = std::move(*Arena::create(8u << 20));
    PointCloud cloud = *PointCloud::create(arena, 6000, "cloud");
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
        test::makeSkeletonCloud({.points = 5000, .branches = 8, .seed = seed}, cloud);
        for (float tol : {2.0f, 4.0f, 8.0f}) {
            const Partition expected = pclPartition(cloud, tol, 10, 400);
            const Partition got = ourPartition(cloud, tol, 10, 400);
            EXPECT_TRUE(got == expected) << "seed " << seed << " tol " << tol << ": " << got.size()
                                         << " clusters, PCL " << expected.size();
        }
    }
}

}  // namespace
}  // namespace pickline::clustering
