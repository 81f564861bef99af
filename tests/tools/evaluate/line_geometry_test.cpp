#include "tools/evaluate/line_geometry.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

namespace pickline {
namespace {

using V = Eigen::Vector3d;

TEST(LineGeometry, PointToSegmentUsesTheNearestPointOrAnEnd) {
    EXPECT_DOUBLE_EQ(pointSegmentDistance_mm(V(5, 3, 0), V(0, 0, 0), V(10, 0, 0)), 3.0);
    EXPECT_DOUBLE_EQ(pointSegmentDistance_mm(V(13, 4, 0), V(0, 0, 0), V(10, 0, 0)), 5.0);
    EXPECT_DOUBLE_EQ(pointSegmentDistance_mm(V(1, 1, 1), V(1, 1, 2), V(1, 1, 2)), 1.0);
}

TEST(LineGeometry, SegmentDistanceIsZeroForTheSameSegmentEitherWay) {
    const V a(10, 20, 800), b(60, -10, 820);
    EXPECT_DOUBLE_EQ(segmentDistance_mm(a, b, a, b), 0.0);
    EXPECT_DOUBLE_EQ(segmentDistance_mm(a, b, b, a), 0.0);
}

TEST(LineGeometry, SegmentDistanceOfAParallelOffsetIsTheOffset) {
    EXPECT_DOUBLE_EQ(segmentDistance_mm(V(0, 0, 700), V(100, 0, 700), V(0, 7, 700), V(100, 7, 700)),
                     7.0);
}

TEST(LineGeometry, SegmentDistanceIsSymmetric) {
    const V a0(0, 0, 0), a1(100, 0, 0), b0(20, 10, 0), b1(40, 30, 5);
    EXPECT_DOUBLE_EQ(segmentDistance_mm(a0, a1, b0, b1), segmentDistance_mm(b0, b1, a0, a1));
    // Hand-computed: b0 -> a: 10, b1 -> a: sqrt(925); a0 -> b: sqrt(500), a1 -> b: |(60,-30,-5)|.
    const double want =
        (10.0 + std::sqrt(925.0) + std::sqrt(500.0) + std::sqrt(3600.0 + 900.0 + 25.0)) / 4.0;
    EXPECT_NEAR(segmentDistance_mm(a0, a1, b0, b1), want, 1e-12);
}

TEST(LineGeometry, LineAngleIsAcuteAndIgnoresOrientation) {
    EXPECT_NEAR(lineAngle_deg(V(1, 0, 0), V(1, 0, 0)), 0.0, 1e-12);
    EXPECT_NEAR(lineAngle_deg(V(1, 0, 0), V(-3, 0, 0)), 0.0, 1e-12);
    EXPECT_NEAR(lineAngle_deg(V(1, 0, 0), V(0, 2, 0)), 90.0, 1e-12);
    const double c = std::cos(30.0 * std::numbers::pi / 180.0);
    const double s = std::sin(30.0 * std::numbers::pi / 180.0);
    EXPECT_NEAR(lineAngle_deg(V(1, 0, 0), V(-c, 0, -s)), 30.0, 1e-9);
}

TEST(LineGeometry, VectorAngleKeepsOrientation) {
    EXPECT_NEAR(vectorAngle_deg(V(0, 0, 1), V(0, 0, -1)), 180.0, 1e-12);
    EXPECT_NEAR(vectorAngle_deg(V(0, 0, 1), V(0, 1, 1)), 45.0, 1e-12);
}

}  // namespace
}  // namespace pickline
