#include "tools/handeye/pose_math.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>
#include <Eigen/SVD>

#include "tools/scenegen/fixed_trig.hpp"

namespace pickline::handeye {

QuaternionPose toQuaternionPose(const RigidTransform& t) noexcept {
    Eigen::Quaterniond q(t.rotation);
    q.normalize();
    if (q.w() < 0.0) q.coeffs() = -q.coeffs();
    return {q.w(),
            q.x(),
            q.y(),
            q.z(),
            t.translation_mm.x(),
            t.translation_mm.y(),
            t.translation_mm.z()};
}

RigidTransform fromQuaternionPose(const QuaternionPose& p) noexcept {
    Eigen::Quaterniond q(p.qw, p.qx, p.qy, p.qz);
    q.normalize();
    RigidTransform t;
    t.rotation = q.toRotationMatrix();
    t.translation_mm = Eigen::Vector3d(p.x_mm, p.y_mm, p.z_mm);
    return t;
}

double rotationDifference_deg(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) noexcept {
    const Eigen::Matrix3d d = a.transpose() * b;
    // atan2 of the sine and cosine parts keeps precision at small angles, where acos loses it.
    const Eigen::Vector3d s(d(2, 1) - d(1, 2), d(0, 2) - d(2, 0), d(1, 0) - d(0, 1));
    const double c = (d.trace() - 1.0) * 0.5;
    return std::atan2(0.5 * s.norm(), c) * (180.0 / scenegen::kPi);
}

Eigen::Matrix3d axisAngleRotation(const Eigen::Vector3d& axis, double angle_rad) noexcept {
    const Eigen::Vector3d a = axis.normalized();
    const double c = scenegen::fixedCos(angle_rad);
    const double s = scenegen::fixedSin(angle_rad);
    Eigen::Matrix3d k;
    k << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
    return Eigen::Matrix3d::Identity() + s * k + (1.0 - c) * (k * k);
}

Eigen::Vector3d randomUnitVector(Random& random) noexcept {
    for (;;) {
        const Eigen::Vector3d v(random.uniform(-1.0, 1.0), random.uniform(-1.0, 1.0),
                                random.uniform(-1.0, 1.0));
        const double n2 = v.squaredNorm();
        if (n2 > 0.01 && n2 <= 1.0) return v / std::sqrt(n2);
    }
}

RigidTransform randomPerturbation(Random& random, double rotationSigma_deg,
                                  double translationSigma_mm) noexcept {
    RigidTransform t;
    const Eigen::Vector3d axis = randomUnitVector(random);
    const double angle_rad = rotationSigma_deg * random.normalish() * (scenegen::kPi / 180.0);
    t.rotation = axisAngleRotation(axis, angle_rad);
    for (int i = 0; i < 3; ++i) t.translation_mm[i] = translationSigma_mm * random.normalish();
    return t;
}

RigidTransform meanTransform(std::span<const RigidTransform> transforms) noexcept {
    RigidTransform mean;
    if (transforms.empty()) return mean;
    Eigen::Matrix3d r = Eigen::Matrix3d::Zero();
    Eigen::Vector3d t = Eigen::Vector3d::Zero();
    for (const RigidTransform& x : transforms) {
        r += x.rotation;
        t += x.translation_mm;
    }
    const double n = static_cast<double>(transforms.size());
    r /= n;
    t /= n;
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(r, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d fix = Eigen::Matrix3d::Identity();
    fix(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
    mean.rotation = svd.matrixU() * fix * svd.matrixV().transpose();
    mean.translation_mm = t;
    return mean;
}

}  // namespace pickline::handeye
