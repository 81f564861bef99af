// Pinhole camera with Brown-Conrady distortion [k1, k2, p1, p2, k3], pixel centres at integer
// coordinates (REPLAY-FORMAT.md, calibration.json). Camera frame: x right, y down, z forward, mm.
#pragma once

#include <array>

#include <Eigen/Core>

#include "algorithms/core/error.hpp"

namespace pickline {

struct Intrinsics {
    int width = 0;
    int height = 0;
    double fx = 0.0;
    double fy = 0.0;
    double cx = 0.0;
    double cy = 0.0;
    std::array<double, 5> distortion{};  // k1, k2, p1, p2, k3

    bool hasDistortion() const noexcept {
        for (double d : distortion) {
            if (d != 0.0) return true;
        }
        return false;
    }
};

struct CameraModel {
    Intrinsics intrinsics;
    double depthUnit_mm = 1.0;  // millimetres per depth count (depth cameras only)

    // Checks the model can be used: positive size and focal lengths, finite values,
    // principal point inside the image, depth unit positive.
    Status validate(const char* what) const noexcept;

    // Camera-frame point (mm) to pixel (u right, v down); false when z <= 0.
    bool project(const Eigen::Vector3d& p_mm, Eigen::Vector2d& pixel) const noexcept;
    // Pixel and depth along z (mm) to the camera-frame point. Undistorts with a fixed number of
    // fixed-point iterations, so the result is the same on every machine.
    Eigen::Vector3d backproject(double u, double v, double z_mm) const noexcept;

    // Normalised (x/z, y/z) to distorted normalised coordinates.
    Eigen::Vector2d distort(const Eigen::Vector2d& normalised) const noexcept;
    Eigen::Vector2d undistort(const Eigen::Vector2d& distorted) const noexcept;
};

}  // namespace pickline
