#include "algorithms/core/rigid_transform.hpp"

#include <cmath>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

namespace pickline {
namespace {

TEST(RigidTransform, InverseAndCompose) {
    RigidTransform t;
    t.rotation = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    t.translation_mm = {52.0, -3.0, 10.0};
    ASSERT_TRUE(t.validate("t"));
    const Eigen::Vector3d p(10, 20, 800);
    EXPECT_NEAR((t.inverse().apply(t.apply(p)) - p).norm(), 0.0, 1e-9);
    const RigidTransform both = t.compose(t.inverse());
    EXPECT_NEAR((both.apply(p) - p).norm(), 0.0, 1e-9);
}

TEST(RigidTransform, ValidateRejectsNonRotations) {
    RigidTransform t;
    t.rotation(0, 0) = 2.0;
    EXPECT_FALSE(t.validate("scaled"));
    RigidTransform mirror;
    mirror.rotation(2, 2) = -1.0;
    EXPECT_FALSE(mirror.validate("mirror"));
    RigidTransform nan;
    nan.translation_mm.x() = std::nan("");
    EXPECT_FALSE(nan.validate("nan"));
}

}  // namespace
}  // namespace pickline
