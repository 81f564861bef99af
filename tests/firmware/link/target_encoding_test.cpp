#include "firmware/protocol/target_encoding.hpp"

#include <cmath>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "firmware/protocol/message_text.hpp"

namespace pickline {
namespace {

TEST(TargetEncoding, RoundsToDecimillimetresAndSaturates) {
    bool sat = false;
    EXPECT_EQ(toDecimillimetres(12.34f, &sat), 123);
    EXPECT_EQ(toDecimillimetres(-12.36f, &sat), -124);
    EXPECT_FALSE(sat);
    EXPECT_EQ(toDecimillimetres(5000.0f, &sat), 32767);
    EXPECT_TRUE(sat);
    sat = false;
    EXPECT_EQ(toDecimillimetres(std::nanf(""), &sat), 0);
    EXPECT_TRUE(sat);
    EXPECT_EQ(toUnit1e4(-1.5f), -10000);
    EXPECT_EQ(toConfidence255(0.5f), 128);
    EXPECT_EQ(toConfidence255(-1.0f), 0);
    EXPECT_EQ(toConfidence255(2.0f), 255);
}

TEST(TargetEncoding, LineInCameraAndBaseFrames) {
    PickingLine line;
    line.clusterId = 4;
    line.p0_mm = {10.0f, 20.0f, 900.0f};
    line.p1_mm = {10.0f, -30.0f, 900.0f};
    line.pickingPoint_mm = line.p1_mm;
    line.direction = {0.0f, -1.0f, 0.0f};
    line.confidence = 0.8f;
    line.support = 70000;
    const pl_message cam = encodeLine(line, 5, 1, nullptr);
    EXPECT_EQ(cam.u.line.ref, PL_REF_CAMERA);
    EXPECT_EQ(cam.u.line.p0.z, 9000);
    EXPECT_EQ(cam.u.line.direction.y, -10000);
    EXPECT_EQ(cam.u.line.support, 0xFFFF);
    EXPECT_EQ(cam.u.line.cluster, 4);
    RigidTransform baseFromCamera;
    baseFromCamera.rotation = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
    baseFromCamera.translation_mm = {0.0, 0.0, 500.0};
    const pl_message base = encodeLine(line, 5, 1, &baseFromCamera);
    EXPECT_EQ(base.u.line.ref, PL_REF_BASE);
    // x stays; (y, z) = (20, 900) rotates to (-900, 20), then +500 in z.
    EXPECT_EQ(base.u.line.p0.x, 100);
    EXPECT_EQ(base.u.line.p0.y, -9000);
    EXPECT_EQ(base.u.line.p0.z, 5200);
    EXPECT_EQ(base.u.line.direction.z, -10000);
    char text[512];
    describeMessage(base, text, sizeof text);
    EXPECT_NE(std::string(text).find("LINE frame=5 #1 base"), std::string::npos) << text;
}

TEST(TargetEncoding, FruitFlagsAndSaturation) {
    FruitPose f;
    f.centre_mm = {4000.0f, 0.0f, 800.0f};
    f.radius_mm = 36.56f;
    f.branchId = -1;
    f.flags = kFruitPoseNoBranch;
    const pl_message m = encodeFruit(f, 1, 0, nullptr);
    EXPECT_EQ(m.u.fruit.ref, PL_REF_CAMERA | PL_FLAG_SATURATED);
    EXPECT_EQ(m.u.fruit.radius, 366);
    EXPECT_EQ(m.u.fruit.branch, PL_NO_BRANCH_ID);
    EXPECT_EQ(m.u.fruit.flags, PL_FRUIT_NO_BRANCH);
}

}  // namespace
}  // namespace pickline
