#include "algorithms/core/camera_model.hpp"

#include <gtest/gtest.h>

namespace pickline {
namespace {

CameraModel kinectDepth() {
    CameraModel m;
    m.intrinsics = {512, 424, 365.0, 365.0, 256.0, 212.0, {0, 0, 0, 0, 0}};
    return m;
}

TEST(CameraModel, ProjectBackprojectRoundTrip) {
    const CameraModel m = kinectDepth();
    ASSERT_TRUE(m.validate("depth"));
    const Eigen::Vector3d p(-120.0, 80.0, 900.0);
    Eigen::Vector2d px;
    ASSERT_TRUE(m.project(p, px));
    EXPECT_NEAR(px.x(), 256.0 + 365.0 * -120.0 / 900.0, 1e-9);
    const Eigen::Vector3d back = m.backproject(px.x(), px.y(), 900.0);
    EXPECT_NEAR((back - p).norm(), 0.0, 1e-9);
    EXPECT_FALSE(m.project(Eigen::Vector3d(0, 0, -1), px));
}

TEST(CameraModel, DistortionRoundTrip) {
    CameraModel m = kinectDepth();
    m.intrinsics.distortion = {0.09, -0.27, 0.001, -0.0005, 0.09};
    const Eigen::Vector3d p(150.0, -100.0, 700.0);
    Eigen::Vector2d px;
    ASSERT_TRUE(m.project(p, px));
    const Eigen::Vector3d back = m.backproject(px.x(), px.y(), 700.0);
    EXPECT_NEAR((back - p).norm(), 0.0, 1e-3);
}

TEST(CameraModel, ValidateRejectsNonsense) {
    CameraModel m = kinectDepth();
    m.intrinsics.fx = 0.0;
    EXPECT_FALSE(m.validate("depth"));
    m = kinectDepth();
    m.intrinsics.cx = 900.0;
    EXPECT_FALSE(m.validate("depth"));
    m = kinectDepth();
    m.depthUnit_mm = -1.0;
    EXPECT_FALSE(m.validate("depth"));
    m = kinectDepth();
    m.intrinsics.width = 0;
    EXPECT_FALSE(m.validate("depth"));
}

}  // namespace
}  // namespace pickline
