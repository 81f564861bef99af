// The geometry feature of the citrus paper (Sec. 2.2.4.1): a viewpoint feature histogram (VFH,
// Rusu et al. 2010) in the paper's small form, from per-point surface normals of one cluster:
//   - viewpoint angle (12 bins): the angle between each point's normal and the direction from the
//     cluster's centroid to the camera, 0..90 deg in 7.5 deg bins (normals face the camera, so
//     larger angles do not occur; they land in the last bin);
//   - point-pair angles (27 bins): for each point p with normal n against the centroid c with the
//     cluster's mean normal u, the Darboux frame u, v = u x (p - c) / |p - c|, w = u x v gives
//     alpha = v . n, phi = u . (p - c) / |p - c| and theta = atan2(w . n, u . n); each is split
//     into 3 equal bins over its range ([-1, 1], [-1, 1], [-pi, pi]) and the triple indexes one of
//     3 x 3 x 3 bins (the paper's "roll, pitch and yaw" encoding).
// Both histograms are fractions of the points used (they sum to 1; all 0 when no point has a
// normal), so the feature does not grow with the cluster's size.
//
// Normals come from the organised depth grid: n = (P(u+s, v) - P(u-s, v)) x (P(u, v+s) - P(u, v-s))
// at the point's depth pixel with the sampling stride s, turned to face the camera; a point whose
// four neighbours are not all valid or differ in depth by more than maxDepthStep_mm has none.
// Double arithmetic in a fixed order, atan2 and sqrt only: the same on x86_64 and aarch64.
#pragma once

#include <cstdint>
#include <span>

#include "algorithms/core/point_cloud.hpp"
#include "algorithms/registration/xyz_planes.hpp"

namespace pickline::pipelines {

struct ViewpointHistograms {
    static constexpr int kViewpointBins = 12;
    static constexpr int kPairBins = 27;
    static constexpr int kSize = kViewpointBins + kPairBins;  // 39
};

struct NormalParams {
    int stride = 1;                 // pixel offset of the neighbours (the candidate stride)
    float maxDepthStep_mm = 30.0f;  // neighbours farther apart in depth are another surface
};

// The unit normal at depth pixel `pixel` (row-major index), facing the camera; false when the
// neighbours do not allow one.
bool organisedNormal(const registration::XyzPlanes& xyz, std::uint32_t pixel, const NormalParams& params,
                     float n[3]) noexcept;

// The 39 histogram values of the points idx of `cloud` (normals from `xyz`) into out[0..39).
// Returns how many points had a normal.
std::uint32_t viewpointHistograms(const PointCloud& cloud, std::span<const std::uint32_t> idx,
                                  const registration::XyzPlanes& xyz, const NormalParams& params,
                                  std::span<float, ViewpointHistograms::kSize> out) noexcept;

}  // namespace pickline::pipelines
