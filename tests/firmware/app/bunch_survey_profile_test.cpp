// The bunch_survey profile on its own: the detector from [bunch_survey] detector_model (the tiny
// seeded test detector, whose boxes mean nothing), the pipeline behind it, and the bunch targets.
#include <cstdlib>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "firmware/app/profile_registry.hpp"
#include "firmware/app/profiles/bunch_survey_profile.hpp"
#include "tests/support/files.hpp"

namespace pickline {
namespace {

using ::testing::HasSubstr;

using ::pickline::test::sourcePath;

Calibration calibration() {
    Calibration c;
    c.depth.intrinsics = {64, 48, 60.0, 60.0, 31.5, 23.5, {0, 0, 0, 0, 0}};
    c.colour.intrinsics = {128, 96, 120.0, 120.0, 63.5, 47.5, {0, 0, 0, 0, 0}};
    return c;
}

struct Configured {
    Arena arena;
    FrameTargets targets;
};

TEST(BunchSurveyProfile, IsRegisteredAndNeedsADetectorModel) {
    const ProfileEntry* e = findProfile("bunch_survey");
    ASSERT_NE(e, nullptr);
    auto p = e->make(ProfileSettings{});
    EXPECT_FALSE(p->needsLabels());
    EXPECT_EQ(p->outputs(), kTargetBunches);
    Config config;
    config.sourceName = "test.toml";
    Arena sizing = Arena::sizing();
    const Status s = p->configure(config, calibration(), sizing);
    ASSERT_FALSE(s.has_value());
    EXPECT_THAT(s.error().message(), HasSubstr("test.toml: profile bunch_survey needs bunch_survey.detector_model"));

    BunchSurveySettings wrongKind;
    wrongKind.detectorModel = sourcePath("tests/data/dnn/tiny_seg.onnx");
    BunchSurveyProfile seg(wrongKind);
    const Status k = seg.configure(config, calibration(), sizing);
    ASSERT_FALSE(k.has_value());
    EXPECT_THAT(k.error().message(), HasSubstr("but this model is used as a detection model"));
}

TEST(BunchSurveyProfile, DetectsAndReportsBunchesInPickingOrder) {
    BunchSurveySettings settings;
    settings.detectorModel = sourcePath("tests/data/detection/tiny_det.onnx");
    BunchSurveyProfile profile(settings);
    Config config;
    config.handEye.to = HandEyeKind::kBase;
    config.handEye.z_mm = 300.0;
    Arena sizing = Arena::sizing();
    const Status s = profile.configure(config, calibration(), sizing);
    ASSERT_TRUE(s.has_value()) << s.error().message();
    Configured run{std::move(*Arena::create(sizing.used() + (1 << 16))), {}};
    ASSERT_TRUE(profile.configure(config, calibration(), run.arena).has_value());
    ASSERT_TRUE(run.targets.bunches.configure(64, run.arena, "targets.bunches").has_value());
    EXPECT_FALSE(profile.robotFrameIsCameraFrame());

    // A red-on-green colour image and a wall at 900 mm: the seeded detector finds boxes somewhere.
    std::vector<Rgb8> colour(128 * 96, Rgb8{90, 140, 50});
    for (int y = 20; y < 70; ++y) {
        for (int x = 30; x < 100; ++x) colour[static_cast<std::size_t>(y * 128 + x)] = Rgb8{200, 40, 50};
    }
    std::vector<std::uint16_t> depth(64 * 48, 900);
    RgbdFrame frame;
    frame.colour = ColourView::packed(colour.data(), 128, 96);
    frame.depth = DepthView::packed(depth.data(), 64, 48);
    StageTimer timer;
    run.targets.clear();
    const Status p = profile.process(frame, ConstLabelView{}, run.targets, timer);
    ASSERT_TRUE(p.has_value()) << p.error().message();
    EXPECT_THAT(std::string(run.targets.summary), HasSubstr("detections"));
    EXPECT_GT(profile.report().detections, 0u);
    EXPECT_EQ(profile.report().centres.located + profile.report().centres.noDepth, profile.report().detections);
    const auto bunches = profile.pipeline().bunches();
    ASSERT_EQ(run.targets.bunches.size(), bunches.size());
    for (std::size_t i = 0; i < bunches.size(); ++i) {
        const BunchTarget& t = run.targets.bunches[i];
        EXPECT_EQ(t.order, static_cast<std::int32_t>(i));
        EXPECT_EQ(t.fruitCount, bunches[i].box.fruitCount);
        if (i > 0) {
            EXPECT_LE(t.fruitCount, run.targets.bunches[i - 1].fruitCount);
        }
        EXPECT_EQ(t.approach_mm, bunches[i].viewpoint.camera_mm);
        EXPECT_NEAR(bunches[i].viewpoint.robot_mm.z() - bunches[i].viewpoint.camera_mm.z(), 300.0f, 1e-3f);
        // What the BUNCH message carries: the robot-frame viewpoint and the PCA box.
        EXPECT_TRUE(t.hasRobotFrame);
        EXPECT_EQ(t.approachRobot_mm, bunches[i].viewpoint.robot_mm);
        EXPECT_EQ(t.obbCentre_mm, bunches[i].box.obbCentre_mm);
        EXPECT_EQ(t.obbAxes, bunches[i].box.obbAxes);
        EXPECT_EQ(t.obbHalfExtent_mm, bunches[i].box.obbHalfExtent_mm);
    }
    // No colour image: an error, the next frame comes.
    RgbdFrame blind;
    blind.depth = frame.depth;
    EXPECT_FALSE(profile.process(blind, ConstLabelView{}, run.targets, timer).has_value());
}

}  // namespace
}  // namespace pickline
