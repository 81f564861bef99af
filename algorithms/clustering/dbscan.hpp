// DBSCAN with fixed Eps and MinPts over the grid index (litchi paper Sec. II-B-3, Fig. 8).
//
// Neighbourhood N(p) = every point q with squaredDistance(p, q) <= eps^2 (float32, eps^2 rounded
// once), p itself included. The paper calls p a core object when "the number of points in its N
// set is greater than MinPts"; it does not say whether p counts, so both choices are parameters:
//   paper default:  count = |N(p)| (p included),  core when count >  MinPts
//   sklearn:        count = |N(p)| (p included),  core when count >= min_samples
// (sklearn.cluster.DBSCAN counts the sample itself and compares with >=.)
//
// Clusters grow from core points in index order with an explicit FIFO queue; a border point (in
// the N of a core point but not core itself) joins the first cluster that reaches it, i.e. the one
// with the lowest-index seed; this is also sklearn's rule, so partitions and labels coincide.
// Cluster ids are 0, 1, ... in order of their seed (lowest-index core point); noise is kNoise.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "algorithms/clustering/grid_index.hpp"
#include "algorithms/core/arena.hpp"
#include "algorithms/core/error.hpp"
#include "algorithms/core/kernel.hpp"
#include "algorithms/core/point_cloud.hpp"

namespace pickline::clustering {

inline constexpr std::int32_t kNoise = -1;

enum class CoreRule : std::uint8_t {
    kGreaterThan,  // core when count > MinPts (litchi paper Sec. II-B-3)
    kAtLeast,      // core when count >= MinPts (sklearn's min_samples, the original DBSCAN paper)
};

struct CoreDefinition {
    CoreRule rule = CoreRule::kGreaterThan;  // litchi paper Sec. II-B-3: "greater than Minpts"
    bool countSelf = true;                   // the point is in its own Eps-neighbourhood

    // `withSelf` = |N(p)| including p.
    bool isCore(std::uint32_t withSelf, std::uint32_t minPts) const noexcept {
        const std::uint32_t n = countSelf ? withSelf : withSelf - 1;
        return rule == CoreRule::kGreaterThan ? n > minPts : n >= minPts;
    }
    // The smallest |N(p)| (p included) that makes p core: a count may stop there.
    std::uint32_t coreThreshold(std::uint32_t minPts) const noexcept {
        return (rule == CoreRule::kGreaterThan ? minPts + 1 : minPts) + (countSelf ? 0 : 1);
    }
};

struct DbscanParams {
    float eps_mm = 10.0f;
    std::uint32_t minPts = 4;
    CoreDefinition core{};
    // kVector: the distance tests of a cell's run four points a lane (distance_lanes.hpp), the
    // point's own cell counted first, labels kept in the grid's sorted order so that a run's
    // unlabelled points are lanes too. kScalar: the point-by-point form it is checked against.
    // Identical labels and counts; not in the paper.
    Kernel kernel = Kernel::kVector;
};

struct DbscanResult {
    std::uint32_t clusterCount = 0;
    std::uint32_t corePoints = 0;
    std::uint32_t noisePoints = 0;
};

namespace detail {

// Grows clusters from core points; forEachNeighbour(p, visit) must call visit(q) for every q in
// N(p) (p itself may be included). labels and queue hold n entries. Returns the cluster count.
template <typename ForEachNeighbour>
std::uint32_t expandClusters(std::uint32_t n, const std::uint8_t* core, std::int32_t* labels,
                             std::uint32_t* queue, ForEachNeighbour&& forEachNeighbour) noexcept {
    for (std::uint32_t i = 0; i < n; ++i) labels[i] = kNoise;
    std::int32_t clusters = 0;
    for (std::uint32_t seed = 0; seed < n; ++seed) {
        if (labels[seed] != kNoise || core[seed] == 0) continue;
        const std::int32_t id = clusters++;
        labels[seed] = id;
        std::uint32_t head = 0;
        std::uint32_t tail = 0;
        queue[tail++] = seed;
        while (head < tail) {
            const std::uint32_t p = queue[head++];
            forEachNeighbour(p, [&](std::uint32_t q) noexcept {
                if (labels[q] != kNoise) return;
                labels[q] = id;
                if (core[q] != 0) queue[tail++] = q;  // each point is queued at most once
            });
        }
    }
    return static_cast<std::uint32_t>(clusters);
}

}  // namespace detail

class Dbscan {
public:
    // Room for clouds of up to maxPoints points.
    Status configure(std::size_t maxPoints, Arena& arena) noexcept;

    // Labels every point of `cloud` (labels.size() >= cloud.size()): cluster id or kNoise.
    // Fails on a cloud beyond capacity, eps not positive, or a non-finite point.
    Expected<DbscanResult> process(const PointCloud& cloud, const DbscanParams& params,
                                   std::span<std::int32_t> labels) noexcept;

private:
    void prepareBlocks() noexcept;
    void prepareBlocksFromPairs() noexcept;
    std::uint32_t scalarPasses(const PointCloud& cloud, float eps2, std::uint32_t threshold,
                               std::span<std::int32_t> labels, DbscanResult& result) noexcept;
    std::uint32_t vectorPasses(std::size_t n, float eps2, std::uint32_t threshold,
                               std::span<std::int32_t> labels, DbscanResult& result) noexcept;
    [[gnu::noinline]] std::uint32_t vectorCore(std::size_t n, float eps2, std::uint32_t threshold) noexcept;
    [[gnu::noinline]] std::uint32_t vectorExpansion(std::size_t n, float eps2, std::span<std::int32_t> labels,
                                                    DbscanResult& result) noexcept;

    std::size_t maxPoints_ = 0;
    GridIndex grid_;
    std::span<std::uint8_t> core_;
    std::span<std::uint32_t> queue_;
    // Per cell: its occupied 3x3x3 block (27 slots a cell), looked up once per build and shared
    // by every point of the cell in both passes.
    std::span<std::uint32_t> block_;
    std::span<std::uint8_t> blockSize_;
    std::span<std::uint8_t> blockCode_;    // per block entry: its offset from the cell, 0..26
    std::span<std::uint32_t> unlabelled_;  // per cell: points not in a cluster yet
    // Kernel::kVector, per sorted slot of the grid: its label (padded for lane reads; the core
    // test's own-cell counts before that) and its cell halves with the core flag.
    std::span<std::int32_t> slotLabel_;
    std::span<std::uint8_t> slotCore_;
};

}  // namespace pickline::clustering
