// parseConfig on good input: defaults, every type, TOML spellings, origins.
#include <string>

#include "tests/firmware/config/config_test_util.hpp"

namespace pickline {
namespace {

using test::parseOk;

TEST(ParseConfig, OneKeyKeepsEveryOtherDefault) {
    const Config c = parseOk("[output]\nreport_every = 0\n");
    const Config d;
    EXPECT_EQ(c.output.reportEvery, 0);
    EXPECT_EQ(c.camera.source, d.camera.source);
    EXPECT_EQ(c.camera.depthDevice, d.camera.depthDevice);
    EXPECT_EQ(c.limits.maxPoints, d.limits.maxPoints);
    EXPECT_EQ(c.registration.minDepth_mm, 550.0);
    EXPECT_EQ(c.registration.maxDepth_mm, 1200.0);
    EXPECT_EQ(c.link.canBaseId, d.link.canBaseId);
    EXPECT_EQ(c.trigger, TriggerKind::kFreeRun);
    EXPECT_EQ(c.sourceName, "pickline.toml");
}

TEST(ParseConfig, ReadsEveryKind) {
    const Config c = parseOk(
        "[camera]\n"
        "source = \"libcamera\"\n"
        "paced = true\n"
        "frame_timeout_ms = 250\n"
        "[limits]\n"
        "max_png_bytes = 33_554_432\n"
        "[registration]\n"
        "min_depth_mm = 400\n"  // integer for a real key
        "max_depth_mm = 1.5e3\n"
        "[pipeline]\n"
        "profile = 'citrus_fruit'\n"  // literal string
        "segmenter = \"gmm\"\n"
        "[link]\n"
        "kind = \"serial\"\n"
        "serial_baud = 921600\n"
        "can_base_id = 0x7ff\n"
        "[trigger]\n"
        "mode = \"command\"\n");
    EXPECT_EQ(c.camera.source, CameraSourceKind::kLibcamera);
    EXPECT_TRUE(c.camera.paced);
    EXPECT_EQ(c.camera.frameTimeout_ms, 250);
    EXPECT_EQ(c.limits.maxPngBytes, std::size_t{32} << 20);
    EXPECT_EQ(c.registration.minDepth_mm, 400.0);
    EXPECT_EQ(c.registration.maxDepth_mm, 1500.0);
    EXPECT_EQ(c.pipeline.profile, "citrus_fruit");
    EXPECT_EQ(c.pipeline.segmenter, SegmenterKind::kGmm);
    EXPECT_EQ(c.link.kind, LinkKind::kSerial);
    EXPECT_EQ(c.link.serialBaud, 921600);
    EXPECT_EQ(c.link.canBaseId, 0x7ffu);
    EXPECT_EQ(c.trigger, TriggerKind::kCommand);
}

TEST(ParseConfig, InlineAndDottedTables) {
    const Config c = parseOk(
        "camera = { source = \"v4l2\", loop = true }\n"
        "gpio.chip = \"gpiochip1\"\n");
    EXPECT_EQ(c.camera.source, CameraSourceKind::kV4l2);
    EXPECT_TRUE(c.camera.loop);
    EXPECT_EQ(c.gpio.chip, "gpiochip1");
}

TEST(ParseConfig, ByteOrderMarkAndCrLfLineEnds) {
    const Config c =
        parseOk("\xEF\xBB\xBF[camera]\r\nsource = \"v4l2\"\r\n# note\r\nloop = true\r\n");
    EXPECT_EQ(c.camera.source, CameraSourceKind::kV4l2);
    EXPECT_TRUE(c.camera.loop);
    EXPECT_STREQ(originOf(c, "camera.loop"), "pickline.toml:4");
}

TEST(ParseConfig, RangeEndsAreAllowed) {
    const Config c = parseOk(
        "[limits]\nframe_ring = 2\nmax_lines = 1024\n"
        "[gpio]\ntrigger_line = -1\n");
    EXPECT_EQ(c.limits.frameRing, 2);
    EXPECT_EQ(c.limits.maxLines, 1024);
    EXPECT_EQ(c.gpio.triggerLine, -1);
}

TEST(ParseConfig, EmptySectionIsFine) {
    const Config c = parseOk("[camera]\n");
    EXPECT_NE(originOf(c, "camera"), nullptr);
}

TEST(ParseConfig, RecordsWhereEachKeyCameFrom) {
    const Config c = parseOk("# header\n[camera]\nsource = \"v4l2\"\n\n[link]\nkind = \"can\"\n");
    ASSERT_NE(originOf(c, "camera.source"), nullptr);
    EXPECT_STREQ(originOf(c, "camera.source"), "pickline.toml:3");
    EXPECT_STREQ(originOf(c, "link.kind"), "pickline.toml:6");
    EXPECT_STREQ(originOf(c, "camera"), "pickline.toml:2");
    EXPECT_EQ(originOf(c, "camera.loop"), nullptr);
}

}  // namespace
}  // namespace pickline
