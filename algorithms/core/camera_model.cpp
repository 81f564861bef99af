#include "algorithms/core/camera_model.hpp"

#include <cmath>

namespace pickline {

namespace {
constexpr int kUndistortIterations = 10;
}

Status CameraModel::validate(const char* what) const noexcept {
    const Intrinsics& k = intrinsics;
    if (k.width <= 0 || k.height <= 0 || k.width > 16384 || k.height > 16384) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange, "%s: size %dx%d is not a camera image size",
                             what, k.width, k.height);
    }
    if (!(std::isfinite(k.fx) && std::isfinite(k.fy) && k.fx > 0.0 && k.fy > 0.0)) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange, "%s: focal lengths fx=%g fy=%g must be positive",
                             what, k.fx, k.fy);
    }
    if (!(std::isfinite(k.cx) && std::isfinite(k.cy) && k.cx >= 0.0 && k.cy >= 0.0 &&
          k.cx < k.width && k.cy < k.height)) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange,
                             "%s: principal point (%g, %g) lies outside the %dx%d image", what,
                             k.cx, k.cy, k.width, k.height);
    }
    for (double d : k.distortion) {
        if (!std::isfinite(d) || std::fabs(d) > 10.0) {
            return PICKLINE_FAIL(ErrorCode::kOutOfRange, "%s: distortion coefficient %g is not plausible",
                                 what, d);
        }
    }
    if (!(std::isfinite(depthUnit_mm) && depthUnit_mm > 0.0)) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange, "%s: depth_unit_mm %g must be positive", what,
                             depthUnit_mm);
    }
    return {};
}

Eigen::Vector2d CameraModel::distort(const Eigen::Vector2d& n) const noexcept {
    const auto& d = intrinsics.distortion;
    const double x = n.x();
    const double y = n.y();
    const double r2 = x * x + y * y;
    const double radial = 1.0 + r2 * (d[0] + r2 * (d[1] + r2 * d[4]));
    const double xd = x * radial + 2.0 * d[2] * x * y + d[3] * (r2 + 2.0 * x * x);
    const double yd = y * radial + d[2] * (r2 + 2.0 * y * y) + 2.0 * d[3] * x * y;
    return {xd, yd};
}

Eigen::Vector2d CameraModel::undistort(const Eigen::Vector2d& distorted) const noexcept {
    if (!intrinsics.hasDistortion()) {
        return distorted;
    }
    Eigen::Vector2d n = distorted;
    for (int i = 0; i < kUndistortIterations; ++i) {
        const Eigen::Vector2d error = distort(n) - distorted;
        n -= error;
    }
    return n;
}

bool CameraModel::project(const Eigen::Vector3d& p_mm, Eigen::Vector2d& pixel) const noexcept {
    if (!(p_mm.z() > 0.0)) {
        return false;
    }
    Eigen::Vector2d n(p_mm.x() / p_mm.z(), p_mm.y() / p_mm.z());
    if (intrinsics.hasDistortion()) {
        n = distort(n);
    }
    pixel = {intrinsics.fx * n.x() + intrinsics.cx, intrinsics.fy * n.y() + intrinsics.cy};
    return true;
}

Eigen::Vector3d CameraModel::backproject(double u, double v, double z_mm) const noexcept {
    Eigen::Vector2d n((u - intrinsics.cx) / intrinsics.fx, (v - intrinsics.cy) / intrinsics.fy);
    n = undistort(n);
    return {n.x() * z_mm, n.y() * z_mm, z_mm};
}

}  // namespace pickline
