// 3D points of a mask (litchi paper eq. 3): every non-zero pixel of `mask` (e.g. the pruned skeleton,
// depth resolution) with a valid depth becomes a point of `cloud`, taking x/y/z from the registered
// planes (eq. 3 evaluated at configure time through the undistorted rays) and remembering its
// row-major pixel index. Points come in row-major pixel order, so the cloud is deterministic.
#pragma once

#include <cstdint>

#include "algorithms/core/error.hpp"
#include "algorithms/core/image_view.hpp"
#include "algorithms/core/point_cloud.hpp"
#include "algorithms/registration/xyz_planes.hpp"

namespace pickline::registration {

struct MaskPointsStats {
    std::uint32_t maskPixels = 0;  // non-zero mask pixels
    std::uint32_t noDepth = 0;     // mask pixels skipped for no (or out of range) depth
    std::uint32_t added = 0;       // points pushed into the cloud
    std::uint32_t overflow = 0;    // points refused because the cloud was full
};

// Clears `cloud` and fills it. Fails only when the mask and the planes differ in size; a full
// cloud is not a failure but is counted in `overflow` (and in cloud.overflowCount()).
Expected<MaskPointsStats> maskToPoints(ConstLabelView mask, const XyzPlanes& xyz,
                                       PointCloud& cloud) noexcept;

}  // namespace pickline::registration
