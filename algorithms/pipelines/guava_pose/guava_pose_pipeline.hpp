// The guava fruit pose pipeline (guava paper Sec. 2.2.2-2.2.4), from the colour label map and the
// depth image to one FruitPose per fruit:
//
//   registration   depth -> colour labels, XYZ per depth pixel, working range (litchi eq. 1-2)
//   fruit_points   3D points of the aligned fruit mask (guava eq. 1)
//   fruit_clusters Euclidean clustering, 4 mm (Sec. 2.2.2); components below minFruitPoints are noise
//   centres        per cluster: the mean ("bounding box" method), the least-squares sphere, or a
//                  RANSAC sphere (Sec. 2.2.2, Sec. 3.2); the sphere methods give the radius
//   thinning       Zhang-Suen skeleton of the aligned twig mask (Sec. 2.2.3 thins the branch map)
//   branch_points  3D points of the skeleton
//   segments       RANSAC multiple 3D line segments, 15 mm / 4000 / 40 (Sec. 2.2.3)
//   merge          clusters whose fitted spheres nearly coincide, or whose smaller one lies on the
//                  larger one's sphere, are fragments of one fruit that a leaf or twig in front cut
//                  apart: merged and fitted again (pipeline choice)
//   poses          mother branch = nearest segment (eq. 3), pose = unit vector from its nearest
//                  point to the fruit centre (Sec. 2.2.4)
//
// A fruit whose nearest segment is farther than maxBranchDistance_mm has no mother branch: it gets
// kFruitPoseNoBranch, branch id -1 and, instead of a guess, the viewing ray reversed (the unit
// vector from the centre toward the camera: the arm approaches along the line of sight).
// When a sphere fit fails or gives a radius outside [minRadius_mm, maxRadius_mm], the centre falls
// back to the mean and the radius is estimated from the cluster's spread (kFruitPoseRadiusEstimated).
//
// Confidence: the share of the cluster's points within sphereInlier_mm of the fitted sphere's
// surface (a measure of how sphere-like the cluster is); 0 for a fruit whose centre fell back, and
// 0 when the points do not face the camera on the fitted sphere (mean cosine between its outward
// normal and the direction to the camera below minFacing: an arc of points fitted edge-on).
// With a sphere method, clusters below minConfidence are not reported (fruit-labelled pixels on a
// leaf or branch behind a fruit's edge make such clusters); the bounding-box method reports all.
//
// The RANSAC generator is re-seeded with `seed` on every frame, so a frame's targets do not depend
// on the frames before it. configure() carves every buffer; process() never allocates.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "algorithms/clustering/euclidean_clustering.hpp"
#include "algorithms/core/arena.hpp"
#include "algorithms/core/camera_model.hpp"
#include "algorithms/core/error.hpp"
#include "algorithms/core/image_view.hpp"
#include "algorithms/core/point_cloud.hpp"
#include "algorithms/core/rigid_transform.hpp"
#include "algorithms/core/targets.hpp"
#include "algorithms/fitting/ransac_segments.hpp"
#include "algorithms/fitting/sphere_fit.hpp"
#include "algorithms/pipelines/stage_hooks.hpp"
#include "algorithms/registration/depth_registration.hpp"
#include "algorithms/registration/mask_points.hpp"
#include "algorithms/skeleton/zhang_suen.hpp"

namespace pickline::pipelines {

enum class FruitCentreMethod : std::uint8_t {
    kBoundingBox,   // guava paper Sec. 2.2.2: the mean of the cluster
    kSphereFit,     // guava paper Sec. 2.2.2: linear least-squares sphere
    kRansacSphere,  // guava paper Sec. 3.2 (its ref. [37]): robust sphere, refitted on inliers
};

enum class MotherBranchDistance : std::uint8_t {
    kSegment,  // distance to the clipped segment, nearest point on it (pipeline choice)
    kLine,     // guava paper eq. 3: distance to the segment's infinite line
};

struct GuavaPoseParams {
    registration::RegistrationParams registration;
    std::size_t maxFruitPoints = 65536;            // capacity: fruit points per frame
    clustering::EuclideanClusteringParams clustering{.tolerance_mm = 4.0f, .minClusterSize = 50};
    std::size_t maxFruits = 256;                   // capacity: clusters per frame
    FruitCentreMethod centre = FruitCentreMethod::kSphereFit;
    double minRadius_mm = 10.0;                    // plausible fitted radii; others fall back
    double maxRadius_mm = 90.0;
    double sphereInlier_mm = 5.0;                  // confidence and RANSAC inlier distance
    std::uint32_t sphereIterations = 200;          // RANSAC sphere candidates
    double mergeFraction = 0.6;                    // fragments whose centres are closer than this
                                                   // times the larger radius are one fruit
    double mergeOnSphere = 0.8;                    // or this share of the smaller one's points lies
                                                   // within 2 sphereInlier_mm of the larger's sphere
                                                   // (both 0: no merging)
    double minConfidence = 0.6;                    // sphere methods: fewer on the sphere is no fruit
    double minFacing = 0.3;                        // a sphere whose points are not on its camera side
    skeleton::ZhangSuenParams thinning;
    std::size_t maxBranchPoints = 16384;           // capacity: skeleton points per frame
    fitting::RansacSegmentsParams segments;        // 15 mm / 4000 / 40, capacities set here
    std::size_t maxSegments = 64;
    std::uint64_t seed = 1;
    MotherBranchDistance branchDistance = MotherBranchDistance::kSegment;
    double maxBranchDistance_mm = 150.0;           // farther: no mother branch
    bool motherBranchAbove = false;                // only segments whose nearest point is above
                                                   // the centre (up: segments.up) can be mother
};

struct GuavaPoseReport {
    registration::RegistrationStats registration;
    registration::MaskPointsStats fruitPoints;
    clustering::EuclideanClusteringResult clustering;
    std::uint32_t fruits = 0;            // poses written
    std::uint32_t fallbacks = 0;         // centres that fell back to the mean
    std::uint32_t merged = 0;            // clusters merged into another one (fragments of a fruit)
    std::uint32_t rejected = 0;          // clusters below minConfidence: not a fruit
    std::uint32_t noBranch = 0;          // poses without a mother branch
    std::uint32_t skeletonPixels = 0;
    registration::MaskPointsStats branchPoints;
    fitting::RansacSegmentsResult segments;
    std::uint32_t overflow = 0;          // fruits refused by a full output
    bool partial = false;                // a capacity was reached: some points, fruits or segments dropped
};

class GuavaPosePipeline {
public:
    Status configure(const GuavaPoseParams& params, const CameraModel& depthCamera,
                     const CameraModel& colourCamera, const RigidTransform& colourFromDepth,
                     Arena& arena) noexcept;

    // depth: the depth camera's image; colourLabels: classes per colour pixel (labels.hpp).
    // Poses go to fruits[0 .. report.fruits), in cluster order, ids 0, 1, ...; branch ids index
    // segments(). The rest of `fruits` is untouched.
    Expected<GuavaPoseReport> process(ConstDepthView depth, ConstLabelView colourLabels,
                                      std::span<FruitPose> fruits,
                                      const StageHooks& hooks = {}) noexcept;

    // Intermediate results of the last process() (this object's memory).
    ConstLabelView alignedLabels() const noexcept { return registration_.alignedLabels(); }
    ConstLabelView skeleton() const noexcept { return skeleton_; }
    const PointCloud& fruitPoints() const noexcept { return fruitCloud_; }
    std::span<const std::int32_t> fruitLabels() const noexcept {
        return std::span<const std::int32_t>(fruitLabels_).first(fruitCloud_.size());
    }
    const PointCloud& branchPoints() const noexcept { return branchCloud_; }
    std::span<const fitting::Segment3> segments() const noexcept {
        return std::span<const fitting::Segment3>(segments_).first(segmentCount_);
    }

private:
    void makeMask(std::uint8_t label) noexcept;
    void groupClusters(std::uint32_t clusterCount) noexcept;
    FruitPose centreOf(std::uint32_t cluster, std::uint32_t& fallbacks) noexcept;
    std::uint32_t mergeFragments(std::uint32_t clusters) noexcept;
    std::uint32_t rootOf(std::uint32_t c) noexcept;
    bool fragmentsOfOneFruit(std::uint32_t i, std::uint32_t j) const noexcept;
    void attachBranch(FruitPose& fruit) const noexcept;

    GuavaPoseParams params_{};
    registration::DepthRegistration registration_;
    clustering::EuclideanClustering clustering_;
    fitting::RansacSphere ransacSphere_;
    skeleton::ZhangSuenThinning thinning_;
    fitting::RansacSegments segmenter_;
    LabelView mask_;
    LabelView skeleton_;
    PointCloud fruitCloud_;
    std::span<std::int32_t> fruitLabels_;
    std::span<std::uint32_t> clusterStart_;  // maxFruits + 1 offsets into clusterOrder_
    std::span<std::uint32_t> clusterFill_;
    std::span<std::uint32_t> clusterOrder_;  // point indices grouped by cluster, index order within
    std::span<FruitPose> candidates_;        // one per cluster, before merging
    std::span<std::uint32_t> parent_;        // union-find over clusters, then the merged ids
    PointCloud branchCloud_;
    std::span<fitting::Segment3> segments_;
    std::uint32_t segmentCount_ = 0;
    Random random_{1};
};

}  // namespace pickline::pipelines
