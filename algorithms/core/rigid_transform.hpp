// A rigid transform p_to = R * p_from + t (millimetres). Names say which frames it joins:
// `colourFromDepth`, `baseFromCamera`.
#pragma once

#include <Eigen/Core>

#include "algorithms/core/error.hpp"

namespace pickline {

struct RigidTransform {
    Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
    Eigen::Vector3d translation_mm = Eigen::Vector3d::Zero();

    static RigidTransform identity() noexcept { return {}; }

    Eigen::Vector3d apply(const Eigen::Vector3d& p_mm) const noexcept {
        return rotation * p_mm + translation_mm;
    }
    Eigen::Vector3d rotate(const Eigen::Vector3d& v) const noexcept { return rotation * v; }

    RigidTransform inverse() const noexcept {
        RigidTransform inv;
        inv.rotation = rotation.transpose();
        inv.translation_mm = -(inv.rotation * translation_mm);
        return inv;
    }
    // (*this) after `first`: p -> this(first(p)).
    RigidTransform compose(const RigidTransform& first) const noexcept {
        RigidTransform out;
        out.rotation = rotation * first.rotation;
        out.translation_mm = rotation * first.translation_mm + translation_mm;
        return out;
    }

    // The rotation must be orthonormal with determinant +1 (within `tolerance`), all finite.
    Status validate(const char* what, double tolerance = 1e-6) const noexcept;
};

}  // namespace pickline
