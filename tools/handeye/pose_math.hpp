// Rigid transforms as the hand-eye tool reads and writes them: a unit quaternion and a translation
// (the form of the configuration's [hand_eye] keys and of the capture folder's poses), the angle
// between rotations, seeded random perturbations, and the mean of transforms that the litchi
// long-close paper's averaging (eq. 3) takes.
#pragma once

#include <span>

#include "algorithms/core/random.hpp"
#include "algorithms/core/rigid_transform.hpp"

namespace pickline::handeye {

// p_to = R(qw, qx, qy, qz) * p_from + (x_mm, y_mm, z_mm).
struct QuaternionPose {
    double qw = 1.0;
    double qx = 0.0;
    double qy = 0.0;
    double qz = 0.0;
    double x_mm = 0.0;
    double y_mm = 0.0;
    double z_mm = 0.0;
};

// The quaternion with qw >= 0 (q and -q are the same rotation; one form keeps files stable).
QuaternionPose toQuaternionPose(const RigidTransform& t) noexcept;
// Normalises the quaternion; callers check its norm first where a file gave it.
RigidTransform fromQuaternionPose(const QuaternionPose& q) noexcept;

// Angle of the rotation a^T b, degrees.
double rotationDifference_deg(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) noexcept;

// Rotation by `angle_rad` about `axis` (normalised here), with the scene generator's fixed sin/cos
// so that a seed gives the same bits on every machine.
Eigen::Matrix3d axisAngleRotation(const Eigen::Vector3d& axis, double angle_rad) noexcept;
Eigen::Vector3d randomUnitVector(Random& random) noexcept;

// A small error: a rotation about a random axis by an angle drawn with standard deviation
// `rotationSigma_deg`, and a translation with `translationSigma_mm` on each axis.
RigidTransform randomPerturbation(Random& random, double rotationSigma_deg,
                                  double translationSigma_mm) noexcept;

// The mean of rigid transforms: translations averaged, and the element-wise mean of the rotation
// matrices (eq. 3 averages the 4x4 matrices) projected back onto the nearest rotation (SVD), since
// a mean of rotation matrices is not itself a rotation. Empty input gives the identity.
RigidTransform meanTransform(std::span<const RigidTransform> transforms) noexcept;

}  // namespace pickline::handeye
