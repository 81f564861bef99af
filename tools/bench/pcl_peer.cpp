// pickline-pcl-peer: PCL's EuclideanClusterExtraction (k-d tree search, 4 mm tolerance, every
// component a cluster) on a workload cloud written by `pickline-bench --write-workloads`, timed as
// a PCL user runs it: tree built and clusters extracted, `repeat` times. Prints one JSON object:
//   {"median_ms": M, "clusters": N, "labels": [cluster per point]}
// for tools/bench/peers.py. Host-only and built only when libpcl-dev is found: PCL is a
// benchmark peer, never a firmware dependency.
//   pickline-pcl-peer CLOUD.npy [REPEAT]
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "tools/bench/npy_file.hpp"
#include "tools/bench/workloads.hpp"

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: pickline-pcl-peer CLOUD.npy [REPEAT]\n");
        return 2;
    }
    const int repeat = argc > 2 ? std::max(1, std::atoi(argv[2])) : 5;
    std::vector<std::size_t> shape;
    std::string error;
    const std::vector<float> xyz = pickline::bench::readNpyFloat32(argv[1], shape, error);
    if (xyz.empty() || shape.size() != 2 || shape[1] != 3) {
        std::fprintf(stderr, "pickline-pcl-peer: %s: %s\n", argv[1], error.empty() ? "not an (n, 3) cloud" : error.c_str());
        return 1;
    }
    pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
    cloud->resize(shape[0]);
    for (std::size_t i = 0; i < shape[0]; ++i) {
        (*cloud)[i].x = xyz[3 * i];
        (*cloud)[i].y = xyz[3 * i + 1];
        (*cloud)[i].z = xyz[3 * i + 2];
    }
    std::vector<double> ms;
    std::vector<pcl::PointIndices> clusters;
    for (int r = 0; r < repeat; ++r) {
        clusters.clear();
        const auto t0 = std::chrono::steady_clock::now();
        pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
        tree->setInputCloud(cloud);
        pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
        ec.setClusterTolerance(pickline::bench::kFruitTolerance_mm);
        ec.setMinClusterSize(1);
        ec.setMaxClusterSize(static_cast<pcl::uindex_t>(shape[0]));
        ec.setSearchMethod(tree);
        ec.setInputCloud(cloud);
        ec.extract(clusters);
        ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    std::sort(ms.begin(), ms.end());
    std::vector<int> labels(shape[0], -1);
    for (std::size_t c = 0; c < clusters.size(); ++c) {
        for (int i : clusters[c].indices) labels[static_cast<std::size_t>(i)] = static_cast<int>(c);
    }
    std::printf("{\"median_ms\": %.4f, \"clusters\": %zu, \"labels\": [", ms[ms.size() / 2], clusters.size());
    for (std::size_t i = 0; i < labels.size(); ++i) std::printf(i == 0 ? "%d" : ",%d", labels[i]);
    std::printf("]}\n");
    return 0;
}
