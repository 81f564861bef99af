#include "tools/handeye/pose_math.hpp"

#include <vector>

#include <gtest/gtest.h>

namespace pickline::handeye {
namespace {

TEST(PoseMath, QuaternionRoundTripKeepsTheTransform) {
    Random random(3);
    for (int i = 0; i < 50; ++i) {
        RigidTransform t;
        t.rotation = axisAngleRotation(randomUnitVector(random), random.uniform(-3.0, 3.0));
        t.translation_mm = {random.uniform(-500, 500), random.uniform(-500, 500),
                            random.uniform(-500, 500)};
        const QuaternionPose q = toQuaternionPose(t);
        EXPECT_GE(q.qw, 0.0);
        const RigidTransform back = fromQuaternionPose(q);
        EXPECT_LT(rotationDifference_deg(t.rotation, back.rotation), 1e-9);
        EXPECT_LT((t.translation_mm - back.translation_mm).norm(), 1e-12);
    }
}

TEST(PoseMath, RotationDifferenceIsTheAngleEvenWhenSmall) {
    const Eigen::Vector3d axis(0.3, -0.5, 0.8);
    for (double deg : {1e-6, 0.01, 1.0, 45.0, 179.0}) {
        const Eigen::Matrix3d r = axisAngleRotation(axis, deg * 3.14159265358979323846 / 180.0);
        EXPECT_NEAR(rotationDifference_deg(Eigen::Matrix3d::Identity(), r), deg,
                    deg * 1e-8 + 1e-12);
    }
}

TEST(PoseMath, MeanOfPerturbedCopiesIsNearTheOriginalAndARotation) {
    Random random(11);
    RigidTransform base;
    base.rotation = axisAngleRotation(Eigen::Vector3d(1, 2, 3), 0.7);
    base.translation_mm = {10, 20, 30};
    std::vector<RigidTransform> copies;
    for (int i = 0; i < 400; ++i)
        copies.push_back(base.compose(randomPerturbation(random, 0.5, 1.0)));
    const RigidTransform mean = meanTransform(copies);
    EXPECT_TRUE(mean.validate("mean", 1e-9).has_value());
    EXPECT_LT(rotationDifference_deg(base.rotation, mean.rotation), 0.1);
    EXPECT_LT((base.translation_mm - mean.translation_mm).norm(), 0.3);
    // Exact copies average to themselves.
    const std::vector<RigidTransform> same(5, base);
    EXPECT_LT(rotationDifference_deg(base.rotation, meanTransform(same).rotation), 1e-9);
}

}  // namespace
}  // namespace pickline::handeye
