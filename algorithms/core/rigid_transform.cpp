#include "algorithms/core/rigid_transform.hpp"

#include <cmath>

#include <Eigen/LU>

namespace pickline {

Status RigidTransform::validate(const char* what, double tolerance) const noexcept {
    if (!rotation.allFinite() || !translation_mm.allFinite()) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange, "%s: rotation or translation is not finite", what);
    }
    const double orthoError =
        (rotation * rotation.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    const double det = rotation.determinant();
    if (orthoError > tolerance || std::fabs(det - 1.0) > tolerance) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange,
                             "%s: rotation is not a proper rotation (|R*R^T - I| = %.3g, det = %.6f)",
                             what, orthoError, det);
    }
    return {};
}

}  // namespace pickline
