#include "firmware/app/hand_eye.hpp"

#include <Eigen/Geometry>

namespace pickline {

Expected<RigidTransform> handEyeTransform(const HandEyeConfig& h) noexcept {
    if (h.to == HandEyeKind::kNone) return RigidTransform::identity();
    const Eigen::Quaterniond q(h.qw, h.qx, h.qy, h.qz);
    RigidTransform t;
    t.rotation = q.normalized().toRotationMatrix();
    t.translation_mm = Eigen::Vector3d(h.x_mm, h.y_mm, h.z_mm);
    PICKLINE_TRY(t.validate("hand_eye"));
    return t;
}

}  // namespace pickline
