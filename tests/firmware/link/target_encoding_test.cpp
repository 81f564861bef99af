#include "firmware/protocol/target_encoding.hpp"

#include <array>
#include <cmath>
#include <string>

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

TEST(TargetEncoding, BunchInCameraAndRobotFrameWithOrientedBox) {
    BunchTarget b;
    b.boxMin_mm = {-50.0f, -60.0f, 1000.0f};
    b.boxMax_mm = {50.0f, 40.0f, 1090.0f};
    b.approach_mm = {0.0f, -60.0f, 900.0f};
    b.approachRobot_mm = {120.04f, -250.06f, 1310.0f};
    b.hasRobotFrame = true;
    b.fruitCount = 300;  // saturates at 255
    b.order = 1;
    b.obbCentre_mm = {1.0f, -10.0f, 1045.0f};
    const Eigen::Matrix3f r = Eigen::AngleAxisf(0.5f, Eigen::Vector3f(1.0f, 2.0f, 2.0f).normalized()).toRotationMatrix();
    b.obbAxes = r;
    b.obbHalfExtent_mm = {70.0f, 45.56f, 30.0f};
    const pl_message m = encodeBunch(b, 44, 3, 9);
    ASSERT_EQ(m.type, PL_MSG_BUNCH);
    const pl_bunch& w = m.u.bunch;
    EXPECT_EQ(w.ref, PL_REF_CAMERA);
    EXPECT_EQ(w.flags, 0);
    EXPECT_EQ(w.survey_id, 9);
    EXPECT_EQ(w.frame_id, 44u);
    EXPECT_EQ(w.index, 3);
    EXPECT_EQ(w.order, 1);
    EXPECT_EQ(w.fruit_count, 255);
    EXPECT_EQ(w.approach.z, 9000);
    EXPECT_EQ(w.approach_base.x, 1200);
    EXPECT_EQ(w.approach_base.y, -2501);
    EXPECT_EQ(w.approach_base.z, 13100);
    EXPECT_EQ(w.obb_centre.z, 10450);
    EXPECT_EQ(w.obb_half.y, 456);
    // The axes come back to 1e-4 per component, and the third is their cross product.
    const Eigen::Vector3f a0(fromUnit1e4(w.obb_axis0.x), fromUnit1e4(w.obb_axis0.y), fromUnit1e4(w.obb_axis0.z));
    const Eigen::Vector3f a1(fromUnit1e4(w.obb_axis1.x), fromUnit1e4(w.obb_axis1.y), fromUnit1e4(w.obb_axis1.z));
    EXPECT_LT((a0 - r.col(0)).cwiseAbs().maxCoeff(), 0.51e-4f);
    EXPECT_LT((a1 - r.col(1)).cwiseAbs().maxCoeff(), 0.51e-4f);
    EXPECT_LT((a0.cross(a1) - r.col(2)).norm(), 3e-4f);
    // Through the wire and back, and as the monitor prints it.
    std::array<std::uint8_t, PL_MAX_PAYLOAD> buf{};
    const int n = pl_encode_payload(&m, buf.data(), buf.size());
    ASSERT_EQ(n, 60);
    pl_message back{};
    ASSERT_EQ(pl_decode_payload(PL_MSG_BUNCH, buf.data(), 60, &back), PL_OK);
    std::array<std::uint8_t, PL_MAX_PAYLOAD> again{};
    ASSERT_EQ(pl_encode_payload(&back, again.data(), again.size()), 60);
    EXPECT_EQ(again, buf);
    EXPECT_EQ(back.u.bunch.obb_axis1.z, w.obb_axis1.z);
    char text[1024];
    describeMessage(back, text, sizeof text);
    const std::string t(text);
    EXPECT_NE(t.find("BUNCH survey=9 frame=44 #3 camera box=(-50.0,-60.0,1000.0)..(50.0,40.0,1090.0)mm "
                     "approach=(0.0,-60.0,900.0)mm approach_base=(120.0,-250.1,1310.0)mm fruits=255 order=1 "
                     "obb centre=(1.0,-10.0,1045.0)mm half=(70.0,45.6,30.0)mm axis0=("),
              std::string::npos)
        << t;

    // No hand-eye transform: the robot-frame approach is marked absent, not sent as a point.
    b.hasRobotFrame = false;
    b.approachRobot_mm = {9000.0f, 0.0f, 0.0f};
    b.obbHalfExtent_mm = {-1.0f, 4000.0f, 0.0f};
    const pl_message none = encodeBunch(b, 44, 3, 0);
    EXPECT_EQ(none.u.bunch.flags, PL_BUNCH_NO_BASE);
    EXPECT_EQ(none.u.bunch.approach_base.x, 0);
    EXPECT_EQ(none.u.bunch.obb_half.x, 0);
    EXPECT_EQ(none.u.bunch.obb_half.y, 32767);
    EXPECT_EQ(none.u.bunch.ref, PL_REF_CAMERA | PL_FLAG_SATURATED);
    describeMessage(none, text, sizeof text);
    EXPECT_NE(std::string(text).find("camera saturated"), std::string::npos) << text;
    EXPECT_NE(std::string(text).find("approach_base=none"), std::string::npos) << text;
    // A robot-frame approach beyond 3276.7 mm clips and says so.
    b.hasRobotFrame = true;
    b.approachRobot_mm = {9000.0f, 0.0f, 0.0f};
    EXPECT_EQ(encodeBunch(b, 44, 3, 0).u.bunch.flags, PL_BUNCH_BASE_SATURATED);
}

TEST(TargetEncoding, SurveyCommandAndFrameSurveyIdAreNamed) {
    pl_message c{};
    c.type = PL_MSG_COMMAND;
    c.u.command = {PL_CMD_SURVEY, 0, 12, 0};
    char text[256];
    describeMessage(c, text, sizeof text);
    EXPECT_NE(std::string(text).find("survey"), std::string::npos) << text;
    pl_message f{};
    f.type = PL_MSG_FRAME;
    f.u.frame.survey_id = 321;
    describeMessage(f, text, sizeof text);
    EXPECT_NE(std::string(text).find("survey=321"), std::string::npos) << text;
}

}  // namespace
}  // namespace pickline
