// Golden tests: the boards' configuration files parse, validate and give the expected values.
#include <cstdlib>
#include <filesystem>
#include <string>

#include "firmware/config/config_schema.hpp"
#include "tests/firmware/config/config_test_util.hpp"

namespace pickline {
namespace {

namespace fs = std::filesystem;

fs::path sourceRoot() {
    const char* root = std::getenv("PICKLINE_SOURCE_DIR");
    return root != nullptr ? fs::path(root) : fs::current_path();
}

Config loadBoard(const char* board) {
    const std::string path = (sourceRoot() / "board" / board / "pickline.toml").string();
    auto loaded = loadConfig(path.c_str());
    EXPECT_TRUE(loaded.has_value()) << loaded.error().message();
    if (!loaded.has_value()) {
        return Config{};
    }
    const Status valid = validateConfig(*loaded);
    EXPECT_TRUE(valid.has_value()) << valid.error().message();
    return *loaded;
}

TEST(BoardFiles, GenericAarch64) {
    const Config c = loadBoard("generic-aarch64");
    EXPECT_EQ(c.camera.source, CameraSourceKind::kV4l2);
    EXPECT_EQ(c.camera.replayDir, "");
    EXPECT_EQ(c.camera.depthDevice, "/dev/video0");
    EXPECT_EQ(c.camera.colourDevice, "/dev/video2");
    EXPECT_EQ(c.camera.frameTimeout_ms, 1000);
    EXPECT_EQ(c.limits.maxColourWidth, 1920);
    EXPECT_EQ(c.limits.maxColourHeight, 1080);
    EXPECT_EQ(c.limits.maxDepthWidth, 1280);
    EXPECT_EQ(c.limits.maxDepthHeight, 720);
    EXPECT_EQ(c.limits.frameRing, 4);
    EXPECT_EQ(c.limits.maxPoints, 50000);
    EXPECT_EQ(c.limits.maxClusters, 64);
    EXPECT_EQ(c.limits.maxLines, 32);
    EXPECT_EQ(c.limits.maxFruits, 256);
    EXPECT_EQ(c.limits.maxPngBytes, std::size_t{16} << 20);
    EXPECT_EQ(c.registration.minDepth_mm, 550.0);
    EXPECT_EQ(c.registration.maxDepth_mm, 1200.0);
    EXPECT_EQ(c.pipeline.profile, "litchi_branch");
    EXPECT_EQ(c.pipeline.segmenter, SegmenterKind::kDnn);
    EXPECT_EQ(c.pipeline.modelPath,
              "/usr/share/pickline/models/litchi-branch-deeplabv3/model.onnx");
    EXPECT_EQ(c.link.kind, LinkKind::kCan);
    EXPECT_EQ(c.link.canInterface, "can0");
    EXPECT_EQ(c.link.canBaseId, 0x300u);
    EXPECT_EQ(c.link.serialDevice, "/dev/ttyS1");
    EXPECT_EQ(c.link.serialBaud, 115200);
    EXPECT_EQ(c.gpio.chip, "gpiochip0");
    EXPECT_EQ(c.gpio.triggerLine, 17);
    EXPECT_EQ(c.gpio.readyLine, 27);
    EXPECT_EQ(c.gpio.faultLine, 22);
    EXPECT_EQ(c.output.targetsOut, "");
    EXPECT_EQ(c.output.profileOut, "");
    EXPECT_EQ(c.output.reportEvery, 30);
    EXPECT_EQ(c.trigger, TriggerKind::kGpio);
}

TEST(BoardFiles, GenericAarch64ListsEveryKey) {
    // The board file is the complete, commented example: every key of the schema is set in it.
    const Config c = loadBoard("generic-aarch64");
    for (const SectionSpec& section : builtinSections()) {
        for (const KeySpec& key : section.keys) {
            const std::string name = std::string(section.name) + "." + key.key;
            EXPECT_NE(originOf(c, name), nullptr) << name << " is missing from the board file";
        }
    }
}

TEST(BoardFiles, HostReplay) {
    const Config c = loadBoard("host-replay");
    const fs::path root = sourceRoot();
    EXPECT_EQ(c.camera.source, CameraSourceKind::kReplay);
    EXPECT_EQ(fs::path(c.camera.replayDir), (root / "scenes/litchi-kinect-v2").lexically_normal());
    EXPECT_FALSE(c.camera.paced);
    EXPECT_FALSE(c.camera.loop);
    EXPECT_EQ(c.limits.maxDepthWidth, 1280);
    EXPECT_EQ(c.limits.maxDepthHeight, 720);
    EXPECT_EQ(c.limits.maxColourWidth, 1920);  // default kept
    EXPECT_EQ(c.registration.minDepth_mm, 550.0);
    EXPECT_EQ(c.registration.maxDepth_mm, 1200.0);
    EXPECT_EQ(c.pipeline.profile, "litchi_branch");
    EXPECT_EQ(c.pipeline.segmenter, SegmenterKind::kTruth);
    EXPECT_EQ(c.link.kind, LinkKind::kNone);
    EXPECT_EQ(c.gpio.chip, "");
    EXPECT_EQ(fs::path(c.output.targetsOut),
              (root / "build/host-replay/targets.jsonl").lexically_normal());
    EXPECT_EQ(fs::path(c.output.profileOut),
              (root / "build/host-replay/profile.json").lexically_normal());
    EXPECT_EQ(c.output.reportEvery, 10);
    EXPECT_EQ(c.trigger, TriggerKind::kFreeRun);
}

TEST(BoardFiles, HostReplayGuava) {
    const fs::path root = sourceRoot();
    const auto c = loadConfig((root / "board/host-replay/guava.toml").string().c_str());
    ASSERT_TRUE(c.has_value()) << c.error().message();
    EXPECT_EQ(fs::path(c->camera.replayDir), (root / "scenes/guava-d435i").lexically_normal());
    EXPECT_EQ(c->registration.minDepth_mm, 500.0);
    EXPECT_EQ(c->registration.maxDepth_mm, 1200.0);
    EXPECT_EQ(c->pipeline.profile, "guava_pose");
    EXPECT_EQ(c->pipeline.segmenter, SegmenterKind::kTruth);
    EXPECT_EQ(c->link.kind, LinkKind::kNone);
}

TEST(BoardFiles, HostReplayFromTheSourceRootGivesRepoRelativePaths) {
    const fs::path before = fs::current_path();
    fs::current_path(sourceRoot());
    const auto loaded = loadConfig("board/host-replay/pickline.toml");
    fs::current_path(before);
    ASSERT_TRUE(loaded.has_value()) << loaded.error().message();
    EXPECT_EQ(loaded->camera.replayDir, "scenes/litchi-kinect-v2");
    EXPECT_EQ(loaded->output.targetsOut, "build/host-replay/targets.jsonl");
}

}  // namespace
}  // namespace pickline
