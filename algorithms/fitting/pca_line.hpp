// One 3D line per cluster by PCA (litchi paper Sec. II-B-4): the mean, the covariance
// C = (1/m) X X^T (double, sums in point index order), its eigen-decomposition by cyclic Jacobi,
// and the first eigenvector as the direction.
//
//   direction  unit, signed so that it points "up" (direction . up > 0; up = -y in the camera
//              frame by default); a line exactly perpendicular to up points toward +x, then +z;
//   p0, p1     mean + t * direction at the smallest and largest projection t of the support, so
//              p0 is the lower end and p1 the upper end;
//   picking    p1 moved `pickingOffset_mm` back along the line toward the bunch (clamped to the
//              segment); the cut goes above the bunch, at the upper end by default;
//   confidence the first component's contribution ratio l1 / (l1 + l2 + l3) (the paper averages
//              78.66 %), eigenvalues clamped at 0 against rounding;
//   support    points in the cluster.
// Clusters with fewer than minSupport points, or with all points equal, get no line (counted).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include <Eigen/Core>

#include "algorithms/core/arena.hpp"
#include "algorithms/core/error.hpp"
#include "algorithms/core/point_cloud.hpp"
#include "algorithms/core/targets.hpp"

namespace pickline::fitting {

struct PcaLineParams {
    std::uint32_t minSupport = 10;     // a line needs a few skeleton pixels; pipeline choice
    float pickingOffset_mm = 0.0f;     // from the upper end toward the bunch; litchi: the upper end
    Eigen::Vector3d up{0.0, -1.0, 0.0};  // REPLAY-FORMAT.md: "up" for the robot is -y
    std::size_t maxClusters = 256;     // capacity: largest cluster id + 1
};

struct PcaLineStats {
    std::uint32_t fitted = 0;             // lines written
    std::uint32_t droppedSmall = 0;       // below minSupport
    std::uint32_t droppedDegenerate = 0;  // zero spread
    std::uint32_t overflow = 0;           // lines refused by a full output
    std::uint32_t ignoredLabels = 0;      // points whose label is >= clusterCount
};

class PcaLineFitter {
public:
    Status configure(const PcaLineParams& params, Arena& arena) noexcept;

    // Fits a line to each cluster 0 .. clusterCount-1 of `labels` (one per point of `cloud`,
    // negative = noise) and writes them, in cluster order, to lines[0 .. stats.fitted). Lines
    // beyond lines.size() are counted in stats.overflow. (PickingLine holds Eigen vectors, which
    // are not trivially copyable, so it cannot live in a FixedVector; a caller-owned span does.)
    Expected<PcaLineStats> process(const PointCloud& cloud, std::span<const std::int32_t> labels,
                                   std::uint32_t clusterCount,
                                   std::span<PickingLine> lines) noexcept;

private:
    struct Accumulator {
        double sum[3];
        double cov[6];  // xx, xy, xz, yy, yz, zz
        double tMin, tMax;
        double direction[3];
        double mean[3];
        std::uint32_t count;
    };
    void accumulateMeans(const PointCloud& cloud, std::span<const std::int32_t> labels,
                         std::uint32_t clusterCount) noexcept;
    void accumulateCovariances(const PointCloud& cloud, std::span<const std::int32_t> labels,
                               std::uint32_t clusterCount) noexcept;
    bool solveDirection(Accumulator& a, float& confidence) const noexcept;
    void accumulateExtents(const PointCloud& cloud, std::span<const std::int32_t> labels,
                           std::uint32_t clusterCount) noexcept;
    PickingLine makeLine(const Accumulator& a, std::int32_t id, float confidence) const noexcept;

    PcaLineParams params_{};
    Eigen::Vector3d up_{0.0, -1.0, 0.0};
    std::span<Accumulator> acc_;
    std::span<float> confidence_;
    std::span<std::uint8_t> usable_;
};

}  // namespace pickline::fitting
