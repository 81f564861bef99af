#include "algorithms/pipelines/bunch_survey/close_viewpoint.hpp"

#include <cmath>

namespace pickline::pipelines {

Status ViewpointParams::validate() const noexcept {
    if (!(std::isfinite(standoff_mm) && standoff_mm >= 0.0f)) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange, "viewpoint: standoff %g mm must be >= 0",
                             static_cast<double>(standoff_mm));
    }
    if (!(minCentreDepth_mm >= 0.0f && maxCentreDepth_mm > minCentreDepth_mm && std::isfinite(maxCentreDepth_mm))) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange,
                             "viewpoint: centre depth range %g..%g mm must be 0 <= min < max",
                             static_cast<double>(minCentreDepth_mm), static_cast<double>(maxCentreDepth_mm));
    }
    return {};
}

CloseViewpoint closeViewpoint(const BunchBox& box, const ViewpointParams& params,
                              const RigidTransform& robotFromCamera) noexcept {
    CloseViewpoint v;
    const Eigen::Vector3f centre = box.centre_mm();
    float z = box.min_mm.z() - params.standoff_mm;
    const float depth = centre.z() - z;
    if (depth < params.minCentreDepth_mm) {
        z = centre.z() - params.minCentreDepth_mm;
        v.clamped = true;
    } else if (depth > params.maxCentreDepth_mm) {
        z = centre.z() - params.maxCentreDepth_mm;
        v.clamped = true;
    }
    v.camera_mm = Eigen::Vector3f(centre.x(), box.min_mm.y(), z);
    v.robot_mm = robotFromCamera.apply(v.camera_mm.cast<double>()).cast<float>();
    return v;
}

}  // namespace pickline::pipelines
