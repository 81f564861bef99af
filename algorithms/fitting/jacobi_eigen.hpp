// Eigen-decomposition of a symmetric 3x3 matrix by cyclic Jacobi rotations with a fixed number of
// sweeps: sqrt and arithmetic only, so the result is bit-identical on every machine (Eigen's
// computeDirect goes through acos/cos/atan2, whose last bits differ between libm builds).
#pragma once

#include <Eigen/Core>

namespace pickline::fitting {

struct SymmetricEigen3 {
    Eigen::Vector3d values = Eigen::Vector3d::Zero();   // descending
    Eigen::Matrix3d vectors = Eigen::Matrix3d::Identity();  // column i belongs to values(i), unit
};

// Six sweeps take a 3x3 from any start to the double rounding floor (convergence is quadratic);
// the loop stops early only when every off-diagonal element is exactly zero.
inline constexpr int kJacobiSweeps = 6;

// Only the upper triangle of `a` is read.
SymmetricEigen3 jacobiEigen3(const Eigen::Matrix3d& a, int sweeps = kJacobiSweeps) noexcept;

}  // namespace pickline::fitting
