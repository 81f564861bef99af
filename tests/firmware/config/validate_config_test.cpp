// validateConfig: the checks between keys, and how command-line overrides satisfy them.
#include <string>

#include "tests/firmware/config/config_test_util.hpp"

namespace pickline {
namespace {

using test::parseOk;
using ::testing::HasSubstr;

std::string validationFailure(const Config& config, ErrorCode code) {
    const Status s = validateConfig(config);
    EXPECT_FALSE(s.has_value()) << "validated but should not";
    if (s.has_value()) {
        return {};
    }
    EXPECT_EQ(s.error().code(), code) << s.error().message();
    return s.error().message();
}

TEST(ValidateConfig, MissingReplayDirNamesTheKeyAndTheFlag) {
    const Config c = parseOk(
        "[camera]\n"
        "loop = true\n"
        "source = \"replay\"\n"
        "[pipeline]\nsegmenter = \"truth\"\n");
    const std::string m = validationFailure(c, ErrorCode::kNotFound);
    EXPECT_THAT(m, HasSubstr("pickline.toml:3: missing required key camera.replay_dir "
                             "(camera.source = \"replay\"); set replay_dir in [camera] or pass "
                             "--replay DIR"));
}

TEST(ValidateConfig, MissingReplayDirWithSourceLeftAtDefaultPointsAtTheSection) {
    const Config c = parseOk("[output]\nreport_every = 5\n\n[camera]\nloop = false\n");
    EXPECT_THAT(validationFailure(c, ErrorCode::kNotFound),
                HasSubstr("pickline.toml:4: missing required key camera.replay_dir"));
}

TEST(ValidateConfig, ReplayOverrideSatisfiesTheRequirement) {
    Config c = parseOk("[camera]\nsource = \"replay\"\n");
    ASSERT_FALSE(validateConfig(c).has_value());
    ASSERT_TRUE(applyOverride(c, "camera.replay_dir", "scenes/litchi-kinect-v2", "--replay"));
    EXPECT_TRUE(validateConfig(c).has_value());
    EXPECT_EQ(c.camera.replayDir, "scenes/litchi-kinect-v2");
    EXPECT_STREQ(originOf(c, "camera.replay_dir"), "--replay");
}

TEST(ValidateConfig, AssigningTheFieldDirectlyAlsoSatisfiesIt) {
    Config c = parseOk("[camera]\nsource = \"replay\"\n");
    c.camera.replayDir = "/data/scene";
    EXPECT_TRUE(validateConfig(c).has_value());
}

TEST(ValidateConfig, MinDepthNotBelowMaxDepth) {
    const Config c = parseOk(
        "[camera]\nreplay_dir = \"s\"\n"
        "[registration]\n"
        "max_depth_mm = 1200\n"
        "min_depth_mm = 1300\n");
    const std::string m = validationFailure(c, ErrorCode::kOutOfRange);
    EXPECT_THAT(m, HasSubstr("pickline.toml:5: registration.min_depth_mm (1300 mm) must be less "
                             "than registration.max_depth_mm (1200 mm, pickline.toml:4)"));
}

TEST(ValidateConfig, MinDepthEqualToMaxDepth) {
    const Config c = parseOk(
        "[camera]\nreplay_dir = \"s\"\n"
        "[registration]\nmin_depth_mm = 800\nmax_depth_mm = 800.0\n");
    EXPECT_THAT(validationFailure(c, ErrorCode::kOutOfRange),
                HasSubstr("registration.min_depth_mm (800 mm) must be less than"));
}

TEST(ValidateConfig, DnnNeedsAModel) {
    const Config c = parseOk(
        "[camera]\nsource = \"v4l2\"\ncalibration_file = \"cal.json\"\n[pipeline]\nsegmenter = \"dnn\"\n");
    EXPECT_THAT(validationFailure(c, ErrorCode::kNotFound),
                HasSubstr("pickline.toml:5: missing required key pipeline.model_path "
                          "(pipeline.segmenter = \"dnn\")"));
}

TEST(ValidateConfig, TruthSegmenterNeedsReplay) {
    const Config c = parseOk("[camera]\nsource = \"v4l2\"\ncalibration_file = \"cal.json\"\n");
    EXPECT_THAT(validationFailure(c, ErrorCode::kInvalidArgument),
                HasSubstr("pipeline.segmenter = \"truth\" reads a replay folder's label maps"));
}

TEST(ValidateConfig, V4l2NeedsDevices) {
    const Config c = parseOk(
        "[camera]\nsource = \"v4l2\"\ncolour_device = \"\"\n"
        "[pipeline]\nsegmenter = \"gmm\"\n");
    EXPECT_THAT(validationFailure(c, ErrorCode::kNotFound),
                HasSubstr("pickline.toml:2: camera.source = \"v4l2\" needs camera.depth_device and "
                          "camera.colour_device"));
}

TEST(ValidateConfig, V4l2NeedsItsCalibration) {
    const Config c = parseOk("[camera]\nsource = \"v4l2\"\n[pipeline]\nsegmenter = \"gmm\"\n");
    EXPECT_THAT(validationFailure(c, ErrorCode::kNotFound),
                HasSubstr("pickline.toml:2: missing required key camera.calibration_file"));
}

TEST(ValidateConfig, V4l2ChecksModeAndTimingKeys) {
    const std::string head = "[pipeline]\nsegmenter = \"gmm\"\n[camera]\nsource = \"v4l2\"\ncalibration_file = \"c.json\"\n";
    EXPECT_THAT(validationFailure(parseOk(head + "depth_device = \"/dev/video4\"\ncolour_device = \"/dev/video4\"\n"),
                                  ErrorCode::kInvalidArgument),
                HasSubstr("are both /dev/video4"));
    EXPECT_THAT(validationFailure(parseOk(head + "colour_width = 641\n"), ErrorCode::kInvalidArgument),
                HasSubstr("camera.colour_width = 641 is odd; yuyv carries pixel pairs"));
    EXPECT_THAT(validationFailure(parseOk(head + "reconnect_min_ms = 900\nreconnect_max_ms = 800\n"),
                                  ErrorCode::kOutOfRange),
                HasSubstr("camera.reconnect_min_ms (900 ms) must not exceed camera.reconnect_max_ms (800 ms)"));
    EXPECT_THAT(validationFailure(parseOk(head + "fps = 90\n"), ErrorCode::kOutOfRange),
                HasSubstr("camera.pairing_tolerance_us = 8000 must be below half the frame period (5555 us at "
                          "90 fps)"));
    const Config good = parseOk(head + "fps = 60\npairing_tolerance_us = 4000\ncolour_format = \"rgb3\"\n");
    EXPECT_TRUE(validateConfig(good).has_value());
    EXPECT_EQ(good.camera.colourFormat, ColourFormatKind::kRgb3);
}

TEST(ValidateConfig, LinkNeedsItsDevice) {
    const Config serial = parseOk(
        "[camera]\nreplay_dir = \"s\"\n"
        "[link]\nkind = \"serial\"\nserial_device = \"\"\n");
    EXPECT_THAT(validationFailure(serial, ErrorCode::kNotFound),
                HasSubstr("pickline.toml:4: missing required key link.serial_device"));
    const Config can = parseOk(
        "[camera]\nreplay_dir = \"s\"\n"
        "[link]\nkind = \"can\"\ncan_interface = \"\"\n");
    EXPECT_THAT(validationFailure(can, ErrorCode::kNotFound),
                HasSubstr("missing required key link.can_interface"));
}

TEST(ValidateConfig, GpioLineNeedsAChip) {
    const Config c = parseOk("[camera]\nreplay_dir = \"s\"\n[gpio]\nfault_line = 4\n");
    EXPECT_THAT(validationFailure(c, ErrorCode::kNotFound),
                HasSubstr("pickline.toml:4: gpio.fault_line = 4 needs gpio.chip"));
}

TEST(ValidateConfig, GpioLinesMustDiffer) {
    const Config c = parseOk(
        "[camera]\nreplay_dir = \"s\"\n"
        "[gpio]\nchip = \"gpiochip0\"\ntrigger_line = 5\nready_line = 5\n");
    EXPECT_THAT(
        validationFailure(c, ErrorCode::kInvalidArgument),
        HasSubstr("pickline.toml:6: gpio.trigger_line and gpio.ready_line are both line 5"));
}

TEST(ValidateConfig, GpioTriggerNeedsTheLine) {
    const Config c = parseOk(
        "[camera]\nreplay_dir = \"s\"\n"
        "[gpio]\nchip = \"gpiochip0\"\n[trigger]\nmode = \"gpio\"\n");
    EXPECT_THAT(validationFailure(c, ErrorCode::kNotFound),
                HasSubstr("pickline.toml:6: trigger.mode = \"gpio\" needs gpio.chip and "
                          "gpio.trigger_line"));
}

TEST(ValidateConfig, CommandTriggerNeedsALink) {
    const Config c = parseOk("[camera]\nreplay_dir = \"s\"\n[trigger]\nmode = \"command\"\n");
    EXPECT_THAT(validationFailure(c, ErrorCode::kInvalidArgument),
                HasSubstr("trigger.mode = \"command\" needs a link"));
}

TEST(ValidateConfig, DefaultsAloneNeedOnlyAReplayFolder) {
    Config c;
    EXPECT_THAT(validationFailure(c, ErrorCode::kNotFound),
                HasSubstr("configuration: missing required key camera.replay_dir"));
    c.camera.replayDir = "scenes/x";
    EXPECT_TRUE(validateConfig(c).has_value());
}

TEST(ApplyOverride, ChecksLikeTheFile) {
    Config c = parseOk("[camera]\nreplay_dir = \"s\"\n");
    const Status bad = applyOverride(c, "pipeline.segmenter", "magic", "--segmenter");
    ASSERT_FALSE(bad.has_value());
    EXPECT_THAT(bad.error().message(),
                HasSubstr("--segmenter: pipeline.segmenter must be one of truth, dnn, gmm; got "
                          "\"magic\""));
    const Status metres = applyOverride(c, "registration.max_depth_mm", "1.5", "--set");
    ASSERT_FALSE(metres.has_value());
    EXPECT_THAT(metres.error().message(), HasSubstr("looks like metres; write 1500"));
    const Status unknown = applyOverride(c, "camera.frame_rate", "30", "--set");
    ASSERT_FALSE(unknown.has_value());
    EXPECT_THAT(unknown.error().message(), HasSubstr("--set: no configuration key camera.frame_rate"));
}

TEST(ApplyOverride, ParsesNumbersBooleansAndNames) {
    Config c = parseOk("[camera]\nreplay_dir = \"s\"\n");
    ASSERT_TRUE(applyOverride(c, "limits.max_points", "1000", "--max-points"));
    ASSERT_TRUE(applyOverride(c, "link.can_base_id", "0x310", "--set"));
    ASSERT_TRUE(applyOverride(c, "registration.max_depth_mm", "1500.5", "--set"));
    ASSERT_TRUE(applyOverride(c, "camera.loop", "true", "--loop"));
    ASSERT_TRUE(applyOverride(c, "pipeline.profile", "guava_pose", "--profile"));
    ASSERT_TRUE(applyOverride(c, "pipeline.segmenter", "gmm", "--segmenter"));
    EXPECT_EQ(c.limits.maxPoints, 1000);
    EXPECT_EQ(c.link.canBaseId, 0x310u);
    EXPECT_EQ(c.registration.maxDepth_mm, 1500.5);
    EXPECT_TRUE(c.camera.loop);
    EXPECT_EQ(c.pipeline.profile, "guava_pose");
    EXPECT_EQ(c.pipeline.segmenter, SegmenterKind::kGmm);
    const Status bad = applyOverride(c, "camera.loop", "yes", "--loop");
    ASSERT_FALSE(bad.has_value());
    EXPECT_THAT(bad.error().message(), HasSubstr("--loop: camera.loop must be true or false"));
}

TEST(ApplyOverride, LaterMessagesNameTheFlag) {
    Config c = parseOk("[camera]\nreplay_dir = \"s\"\n[registration]\nmax_depth_mm = 1200\n");
    ASSERT_TRUE(applyOverride(c, "registration.min_depth_mm", "1250", "--min-depth"));
    EXPECT_THAT(validationFailure(c, ErrorCode::kOutOfRange),
                HasSubstr("--min-depth: registration.min_depth_mm (1250 mm) must be less than "
                          "registration.max_depth_mm (1200 mm, pickline.toml:4)"));
}

}  // namespace
}  // namespace pickline
