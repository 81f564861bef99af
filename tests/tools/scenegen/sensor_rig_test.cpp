#include "tools/scenegen/sensor_rig.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "tools/scenegen/fixed_trig.hpp"

namespace pickline::scenegen {
namespace {

double rotationAngle_deg(const Mat3& r) {
    const double c = (r.m[0] + r.m[4] + r.m[8] - 1.0) * 0.5;
    return std::acos(std::fmin(1.0, c)) * 180.0 / kPi;
}

TEST(SensorRig, KinectV2HasThePaperResolutions) {
    const SensorRig rig = makeSensorRig(defaultSceneParams(Crop::kLitchi, SensorKind::kKinectV2), 1);
    EXPECT_EQ(rig.colour.intrinsics.width, 1920);
    EXPECT_EQ(rig.colour.intrinsics.height, 1080);
    EXPECT_EQ(rig.depth.intrinsics.width, 512);
    EXPECT_EQ(rig.depth.intrinsics.height, 424);
    EXPECT_TRUE(rig.colour.validate("colour").has_value());
    EXPECT_TRUE(rig.depth.validate("depth").has_value());
}

TEST(SensorRig, D435iDepthAtEitherResolution) {
    SceneParams p = defaultSceneParams(Crop::kGuava, SensorKind::kD435i);
    SensorRig rig = makeSensorRig(p, 1);
    EXPECT_EQ(rig.colour.intrinsics.width, 1280);
    EXPECT_EQ(rig.depth.intrinsics.width, 848);
    EXPECT_EQ(rig.depth.intrinsics.height, 480);
    p.depthWidth = 1280;
    p.depthHeight = 720;
    rig = makeSensorRig(p, 1);
    EXPECT_EQ(rig.depth.intrinsics.height, 720);
    EXPECT_NEAR(rig.depth.intrinsics.fx, 424.0 * 1280.0 / 848.0, 1e-9);  // same field of view
}

TEST(SensorRig, TrueExtrinsicsDifferFromCalibrationByTheConfiguredError) {
    const SceneParams p = defaultSceneParams(Crop::kLitchi, SensorKind::kKinectV2);
    const SensorRig rig = makeSensorRig(p, 42);
    const Mat3 delta = rig.trueColourFromDepth.rotation * rig.nominalColourFromDepth.rotation.transposed();
    EXPECT_NEAR(rotationAngle_deg(delta), p.fault.misregistrationRotation_deg, 1e-6);
    EXPECT_NEAR(norm(rig.trueColourFromDepth.translation_mm - rig.nominalColourFromDepth.translation_mm),
                p.fault.misregistrationTranslation_mm, 1e-9);
    EXPECT_EQ(rig.nominalColourFromDepth.translation_mm.x, 52.0);
}

TEST(SensorRig, NoFaultsMeansPerfectCalibration) {
    SceneParams p = defaultSceneParams(Crop::kCitrus, SensorKind::kD435i);
    p.faults = false;
    const SensorRig rig = makeSensorRig(p, 42);
    for (int i = 0; i < 9; ++i) EXPECT_EQ(rig.trueColourFromDepth.rotation.m[i], rig.nominalColourFromDepth.rotation.m[i]);
    EXPECT_EQ(rig.trueColourFromDepth.translation_mm.x, 15.0);
}

}  // namespace
}  // namespace pickline::scenegen
