// Fruit bunches from the 3D fruit centres of the far survey (litchi long/close paper Sec. 2.4 and
// 3.2.2): DBSCAN over the centres (clustering/dbscan.hpp on the grid index), then per bunch
//   - the axis-aligned enclosing box of its fruit centres, padded by boxPadding_mm (camera frame);
//   - the PCA-oriented box: the centres' mean and covariance (double, index order), the axes from
//     fitting/jacobi_eigen.hpp (descending variance; each axis signed so that its largest
//     component is positive, the third the cross product of the first two), the extents of the
//     centres along them, padded likewise;
//   - the picking order: most fruits first (Sec. 3.3.2: "picked in order from most to least"),
//     ties by the nearest box centre to the camera, then by cluster id.
// Bunches go out in picking order. DBSCAN noise (a fruit without MinPts neighbours) is no bunch
// and is counted.
//
// Eps and MinPts: the paper sets them "according to the average size of the real litchi fruit"
// and gives no figures. Eps 40 mm is the centre distance of two touching fruits 40 mm across
// (litchi are 30-40 mm), below that of 35 mm fruits of two bunches 10 mm apart (45 mm); MinPts 2
// with the paper's "greater than" makes a fruit with two others within Eps a core.
//
// Linkage. kFixedEps is the paper's DBSCAN: neighbours within Eps of each other. kTouching follows
// the fruit sizes: fruits i and j are neighbours when their sphere centres are at most
// r_i + r_j + touchTolerance_mm apart, i.e. their surfaces touch within the tolerance, the radii
// being those the detection boxes give (detection/box_centres.hpp, clamped to maxRadius_mm); the
// density rule (MinPts, the core definition, the growth from cores in index order) is DBSCAN's
// (clustering::detail::expandClusters). With surface points (the paper's box-centre depth) the
// sphere centre is the point moved back along its viewing ray by its radius; the boxes are of the
// points as given either way. The neighbour queries run on the grid index with cells of
// 2 maxRadius_mm + touchTolerance_mm, the largest neighbour distance.
//
// configure() carves everything; process() never allocates.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include <Eigen/Core>

#include "algorithms/clustering/dbscan.hpp"
#include "algorithms/core/arena.hpp"
#include "algorithms/core/error.hpp"
#include "algorithms/core/point_cloud.hpp"

namespace pickline::pipelines {

enum class BunchLinkage : std::uint8_t {
    kFixedEps,  // DBSCAN with one Eps for all fruits (the paper)
    kTouching,  // neighbours when the fruit spheres touch within touchTolerance_mm
};

struct BunchBoxParams {
    clustering::DbscanParams dbscan{.eps_mm = 40.0f, .minPts = 2};  // kTouching uses minPts and core only
    BunchLinkage linkage = BunchLinkage::kFixedEps;
    float touchTolerance_mm = 15.0f;  // kTouching: surface gap still linked; 15 mm measured best on development views (models/det/README.md). Pipeline choice
    float maxRadius_mm = 30.0f;       // kTouching: radius estimates clamped here (litchi are 15-20 mm)
    bool surfacePoints = true;        // kTouching: the points are on the visible fruit surface
    float boxPadding_mm = 0.0f;  // the paper boxes the cluster's points
    std::size_t maxFruits = 256;
    std::size_t maxBunches = 64;
};

struct BunchBox {
    std::int32_t id = -1;            // DBSCAN cluster id of this frame
    std::uint32_t fruitCount = 0;
    std::int32_t order = -1;         // 0 = pick first
    Eigen::Vector3f min_mm = Eigen::Vector3f::Zero();  // axis-aligned box, camera frame
    Eigen::Vector3f max_mm = Eigen::Vector3f::Zero();
    Eigen::Vector3f obbCentre_mm = Eigen::Vector3f::Zero();   // PCA-oriented box
    Eigen::Matrix3f obbAxes = Eigen::Matrix3f::Identity();    // columns: unit axes, descending variance
    Eigen::Vector3f obbHalfExtent_mm = Eigen::Vector3f::Zero();  // along each axis
    float distance_mm = 0.0f;        // camera origin to the axis-aligned box's centre

    Eigen::Vector3f centre_mm() const noexcept { return 0.5f * (min_mm + max_mm); }
};

struct BunchBoxStats {
    std::uint32_t bunches = 0;     // written to the output, in picking order
    std::uint32_t noise = 0;       // fruits in no bunch
    std::uint32_t overflow = 0;    // bunches beyond the output's room (the fewest fruits go)
};

class BunchBoxes {
public:
    Status configure(const BunchBoxParams& params, Arena& arena) noexcept;

    // centres: fruit centres (mm). Bunches go to out[0 .. stats.bunches), first to pick first.
    // labels(): each centre's cluster id (or clustering::kNoise) afterwards.
    // radius_mm: each centre's fruit radius (kTouching needs radius_mm.size() >= centres.size()).
    Expected<BunchBoxStats> process(const PointCloud& centres, std::span<const float> radius_mm,
                                    std::span<BunchBox> out) noexcept;
    Expected<BunchBoxStats> process(const PointCloud& centres, std::span<BunchBox> out) noexcept {
        return process(centres, {}, out);
    }

    std::span<const std::int32_t> labels() const noexcept { return labels_; }

private:
    void boxOf(const PointCloud& centres, std::int32_t id, BunchBox& box) const noexcept;
    Expected<clustering::DbscanResult> touching(const PointCloud& centres, std::span<const float> radius_mm) noexcept;

    BunchBoxParams params_{};
    clustering::Dbscan dbscan_;
    std::span<std::int32_t> labels_;
    std::span<BunchBox> all_;          // one per cluster, before ordering
    std::span<std::uint32_t> byOrder_;
    // kTouching: sphere centres, clamped radii, core flags, the growth queue and their grid.
    std::span<float> sx_, sy_, sz_, radius_;
    std::span<std::uint8_t> core_;
    std::span<std::uint32_t> queue_;
    clustering::GridIndex grid_;
};

}  // namespace pickline::pipelines
