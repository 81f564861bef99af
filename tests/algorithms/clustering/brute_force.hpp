// O(n^2) references for the clustering tests: the same squaredDistance, the plainest loops.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "algorithms/clustering/dbscan.hpp"
#include "algorithms/clustering/squared_distance.hpp"
#include "algorithms/core/point_cloud.hpp"

namespace pickline::test {

inline float bruteD2(const PointCloud& c, std::size_t i, std::size_t j) {
    return clustering::squaredDistance(c.x()[i], c.y()[i], c.z()[i], c.x()[j], c.y()[j], c.z()[j]);
}

// Row i: the squared distances to every other point, ascending (eq. 4 and step 2 of the paper).
inline std::vector<std::vector<float>> bruteSortedDistances(const PointCloud& c) {
    std::vector<std::vector<float>> rows(c.size());
    for (std::size_t i = 0; i < c.size(); ++i) {
        for (std::size_t j = 0; j < c.size(); ++j) {
            if (j != i) rows[i].push_back(bruteD2(c, i, j));
        }
        std::sort(rows[i].begin(), rows[i].end());
    }
    return rows;
}

inline std::vector<std::uint32_t> bruteWithin(const PointCloud& c, float qx, float qy, float qz,
                                              float r2) {
    std::vector<std::uint32_t> out;
    for (std::size_t j = 0; j < c.size(); ++j) {
        if (clustering::squaredDistance(qx, qy, qz, c.x()[j], c.y()[j], c.z()[j]) <= r2) {
            out.push_back(static_cast<std::uint32_t>(j));
        }
    }
    return out;
}

// Textbook DBSCAN: neighbourhoods by full scan, seeds in index order, a stack for growth (a
// different order from the FIFO under test; partitions and ids must not depend on it).
inline std::vector<std::int32_t> bruteDbscan(const PointCloud& c, float eps, std::uint32_t minPts,
                                             clustering::CoreDefinition core,
                                             std::uint32_t* clusters = nullptr) {
    const std::size_t n = c.size();
    const float eps2 = eps * eps;
    std::vector<std::vector<std::uint32_t>> nb(n);
    std::vector<bool> isCore(n);
    for (std::size_t i = 0; i < n; ++i) {
        nb[i] = bruteWithin(c, c.x()[i], c.y()[i], c.z()[i], eps2);
        isCore[i] = core.isCore(static_cast<std::uint32_t>(nb[i].size()), minPts);
    }
    std::vector<std::int32_t> labels(n, clustering::kNoise);
    std::int32_t next = 0;
    for (std::size_t i = 0; i < n; ++i) {
        if (labels[i] != clustering::kNoise || !isCore[i]) continue;
        const std::int32_t id = next++;
        labels[i] = id;
        std::vector<std::uint32_t> stack{static_cast<std::uint32_t>(i)};
        while (!stack.empty()) {
            const std::uint32_t p = stack.back();
            stack.pop_back();
            for (std::uint32_t q : nb[p]) {
                if (labels[q] != clustering::kNoise) continue;
                labels[q] = id;
                if (isCore[q]) stack.push_back(q);
            }
        }
    }
    if (clusters != nullptr) *clusters = static_cast<std::uint32_t>(next);
    return labels;
}

}  // namespace pickline::test
