// Euclidean clustering (guava paper Sec. 2.2.2, after Rusu's region growing, its ref. [16]): the
// connected components of the graph in which two points are joined when their distance is below
// the tolerance (4 mm in the paper), found through the grid index instead of a k-d tree.
//
// Neighbour rule: squaredDistance(p, q) < tolerance^2 (float32, tolerance^2 rounded once), strictly
// below, as PCL's EuclideanClusterExtraction does through FLANN's radius search, so that the two
// give the same partition on the same cloud (tested against PCL).
//
// Clusters grow from the lowest-index unlabelled point with an explicit FIFO queue, over the
// grid's cell-sorted copy of the points; a cell whose points are all labelled is skipped whole,
// which is most cells once a cluster has swept through them. A component
// with fewer than minClusterSize or more than maxClusterSize points is not a cluster: its points
// are labelled kNoise (PCL drops such components the same way). Cluster ids are 0, 1, ... in the
// order of their lowest-index point.
//
// configure() carves every buffer; process() never allocates.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "algorithms/clustering/dbscan.hpp"
#include "algorithms/clustering/grid_index.hpp"
#include "algorithms/core/arena.hpp"
#include "algorithms/core/error.hpp"
#include "algorithms/core/kernel.hpp"
#include "algorithms/core/point_cloud.hpp"

namespace pickline::clustering {

struct EuclideanClusteringParams {
    float tolerance_mm = 4.0f;              // guava paper Sec. 2.2.2: "set to 4 mm", after its ref. [4]
    std::uint32_t minClusterSize = 1;       // smaller components are noise
    std::uint32_t maxClusterSize = 0xFFFFFFFFu;  // larger components are dropped too (PCL's rule)
    // kVector: a cell run's distance tests and unvisited checks four points a lane
    // (distance_lanes.hpp); kScalar: point by point. Same visiting order, identical labels; not
    // in the paper.
    Kernel kernel = Kernel::kVector;
};

struct EuclideanClusteringResult {
    std::uint32_t clusterCount = 0;
    std::uint32_t components = 0;        // connected components, kept or not
    std::uint32_t droppedSmall = 0;      // components below minClusterSize
    std::uint32_t droppedLarge = 0;      // components above maxClusterSize
    std::uint32_t noisePoints = 0;       // points of dropped components
};

class EuclideanClustering {
public:
    // Room for clouds of up to maxPoints points.
    Status configure(std::size_t maxPoints, Arena& arena) noexcept;

    // Labels every point of `cloud` (labels.size() >= cloud.size()): cluster id or kNoise.
    // Fails on a cloud beyond capacity, a tolerance that is not positive, min > max, or a
    // non-finite point.
    Expected<EuclideanClusteringResult> process(const PointCloud& cloud,
                                                const EuclideanClusteringParams& params,
                                                std::span<std::int32_t> labels) noexcept;

private:
    std::uint32_t grow(std::uint32_t slot, std::int32_t id, float within2, std::uint32_t tail) noexcept;
    std::uint32_t growLanes(std::uint32_t slot, std::int32_t id, float within2,
                            std::uint32_t tail) noexcept;
    const std::uint32_t* blockOf(std::uint32_t cell) noexcept;

    std::size_t maxPoints_ = 0;
    GridIndex grid_;
    std::span<std::uint32_t> queue_;      // slots of the growing cluster
    std::span<std::int32_t> slotLabel_;   // label per sorted slot, padded for lane reads
    std::span<std::uint32_t> cellLeft_;   // unvisited points per grid cell
    // Per cell: its occupied 3x3x3 block (27 slots a cell), looked up the first time a point of
    // the cell grows and shared by the cell's other points; kBlockUnknown until then.
    static constexpr std::uint8_t kBlockUnknown = 0xFF;
    std::span<std::uint32_t> block_;
    std::span<std::uint8_t> blockSize_;
};

}  // namespace pickline::clustering
