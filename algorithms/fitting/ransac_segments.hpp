// Multiple 3D line-segment detection by RANSAC (guava paper Sec. 2.2.3), on the 3D points of the
// branch skeleton:
//
//   Step 1  two distinct points p1, p2 drawn at random from the remaining points give a candidate
//           line (p1, t = (p1 - p2) / |p1 - p2|); its inliers are the points within
//           inlierThreshold_mm of the line (15 mm in the paper);
//   Step 2  `iterations` candidates (4000 in the paper); if the best has more than minInliers
//           inliers (40 in the paper) it becomes a segment and its inliers leave the point set,
//           otherwise detection stops (also when its largest gap-free run, below, is too short);
//   Step 3  Step 2 again until the set is empty (or too small for a candidate).
//
// Best = the first candidate with the most inliers. With a `confidence` the draws of one segment
// stop early, the usual RANSAC rule: after k draws a line holding a share w of the remaining
// points has been missed with probability (1 - w^2)^k; once that is below 1 - confidence for the
// best line so far, `iterations` is only the ceiling (pipeline choice: the paper's 4000 draws per
// segment cost about 4000 x points distance tests). A segment is refitted to its inliers by PCA
// when `refit` (pipeline choice: the two sampled points fix the direction only to within the
// threshold) and clipped to the extent of its inliers' projections on the line. With
// maxGap_mm > 0, inliers are first cut at gaps: their projections are binned maxGap_mm wide and only the run of consecutive
// occupied bins holding the most inliers stays (a gap of two bins always splits, one under a bin
// never does), so a stray point or another branch that the 15 mm tube meets far along the line
// neither stretches the segment nor leaves the point set with it. Its direction
// points "up" (direction . up >= 0; up = -y in the camera frame) and p0 is the lower end.
//
// Distances are float32 in a fixed order, |(p - p1) x t|^2 against the squared threshold; the
// counting loop stops early once a candidate can no longer beat the best, which does not change
// the result. Draws come from a Random seeded by the caller. configure() carves everything;
// detect() never allocates.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include <Eigen/Core>

#include "algorithms/core/arena.hpp"
#include "algorithms/core/error.hpp"
#include "algorithms/core/point_cloud.hpp"
#include "algorithms/core/random.hpp"

namespace pickline::fitting {

struct RansacSegmentsParams {
    float inlierThreshold_mm = 15.0f;  // guava paper Sec. 2.2.3 Step 1: 15 mm
    std::uint32_t iterations = 4000;   // guava paper Sec. 2.2.3 Step 2: N = 4000
    std::uint32_t minInliers = 40;     // guava paper Sec. 2.2.3 Step 2: "larger than" 40
    bool refit = true;                 // PCA on the inliers; pipeline choice
    double confidence = 0.999;         // stop drawing once a better line would have been drawn
                                       // with this probability; 0 draws all `iterations` (the paper)
    float maxGap_mm = 100.0f;          // a segment is its inliers' largest run along the line without
                                       // a gap over this; 0 keeps all (the paper); pipeline choice
    Eigen::Vector3d up{0.0, -1.0, 0.0};  // REPLAY-FORMAT.md: "up" for the robot is -y
    std::size_t maxPoints = 8192;      // capacity: largest point set
    std::size_t maxSegments = 32;      // capacity: segments per call
};

struct Segment3 {
    Eigen::Vector3d p0_mm = Eigen::Vector3d::Zero();   // lower end
    Eigen::Vector3d p1_mm = Eigen::Vector3d::Zero();
    Eigen::Vector3d direction = Eigen::Vector3d::UnitX();  // unit, p0 -> p1
    std::uint32_t inliers = 0;

    // Closest point of the closed segment to q, and of the infinite line (guava eq. 3).
    Eigen::Vector3d nearestOnSegment(const Eigen::Vector3d& q) const noexcept;
    Eigen::Vector3d nearestOnLine(const Eigen::Vector3d& q) const noexcept;
};

struct RansacSegmentsResult {
    std::uint32_t segments = 0;        // written to the output
    std::uint32_t pointsLeft = 0;      // not in any segment
    std::uint32_t overflow = 0;        // segments refused by a full output
    std::uint64_t distanceTests = 0;   // work done, for tuning
    std::uint64_t candidates = 0;      // two-point candidates drawn
};

class RansacSegments {
public:
    Status configure(const RansacSegmentsParams& params, Arena& arena) noexcept;

    // Detects segments in `cloud` and writes them, in detection order, to out[0 .. segments);
    // labels[i] (when not empty, >= cloud.size()) gets the segment of point i or -1. Fails on a
    // cloud beyond capacity or a labels span too short.
    Expected<RansacSegmentsResult> detect(const PointCloud& cloud, Random& random,
                                          std::span<Segment3> out,
                                          std::span<std::int32_t> labels = {}) noexcept;

private:
    std::uint32_t countInliers(std::uint32_t n, float ax, float ay, float az, float tx, float ty,
                               float tz, std::uint32_t best, std::uint64_t& tests) const noexcept;
    Segment3 makeSegment(std::uint32_t n, float ax, float ay, float az, float tx, float ty,
                         float tz) noexcept;
    std::uint32_t iterationsNeeded(std::uint32_t best, std::uint32_t n,
                                   std::uint32_t limit) const noexcept;
    double projection(std::uint32_t i, const Eigen::Vector3d& origin,
                      const Eigen::Vector3d& direction) const noexcept {
        return (static_cast<double>(x_[i]) - origin.x()) * direction.x() +
               (static_cast<double>(y_[i]) - origin.y()) * direction.y() +
               (static_cast<double>(z_[i]) - origin.z()) * direction.z();
    }
    // The extent [tMin, tMax] of the inliers along the line; false when there are none.
    bool inlierExtent(std::uint32_t n, const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                      double& tMin, double& tMax) const noexcept;
    void keepLargestRun(std::uint32_t n, const Eigen::Vector3d& origin,
                        const Eigen::Vector3d& direction) noexcept;
    std::uint32_t removeInliers(std::uint32_t n, std::int32_t segment,
                                std::span<std::int32_t> labels) noexcept;

    RansacSegmentsParams params_{};
    Eigen::Vector3d up_{0.0, -1.0, 0.0};
    float threshold2_ = 0.0f;
    // Remaining points, compacted after each segment, with their original index.
    std::span<float> x_, y_, z_;
    std::span<std::uint32_t> index_;
    std::span<std::uint8_t> inlier_;  // flags of the accepted candidate
    std::span<std::uint32_t> bins_;   // inliers per gap bin along the line
};

}  // namespace pickline::fitting
