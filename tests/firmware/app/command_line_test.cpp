#include "firmware/app/command_line.hpp"

#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace pickline {
namespace {

Expected<CommandLine> parse(std::vector<const char*> args) {
    args.insert(args.begin(), "pickline");
    return parseCommandLine(static_cast<int>(args.size()), args.data());
}

TEST(CommandLine, EveryFlagInBothSpellings) {
    auto c = parse({"--config", "a.toml", "--replay=scenes/x", "--profile", "inspect", "--segmenter=gmm",
                    "--frames", "12", "--targets-out", "t.jsonl", "--profile-out=p.json", "--paced", "--loop",
                    "--check"});
    ASSERT_TRUE(c) << c.error().message();
    EXPECT_EQ(c->configPath, "a.toml");
    EXPECT_EQ(c->replayDir, "scenes/x");
    EXPECT_EQ(c->profile, "inspect");
    EXPECT_EQ(c->segmenter, SegmenterKind::kGmm);
    EXPECT_EQ(c->frames, 12u);
    EXPECT_EQ(c->targetsOut, "t.jsonl");
    EXPECT_EQ(c->profileOut, "p.json");
    EXPECT_EQ(c->paced, true);
    EXPECT_TRUE(c->loop);
    EXPECT_TRUE(c->check);
    EXPECT_FALSE(c->help);
}

TEST(CommandLine, HelpNeedsNoConfig) {
    auto c = parse({"--help"});
    ASSERT_TRUE(c);
    EXPECT_TRUE(c->help);
    EXPECT_NE(usageText().find("inspect"), std::string::npos);
}

struct BadCase {
    std::vector<const char*> args;
    const char* expect;
};

TEST(CommandLine, UsageErrorsSayWhatIsWrong) {
    const BadCase cases[] = {
        {{}, "--config FILE is required"},
        {{"--config"}, "--config needs a value"},
        {{"--config", "a", "--bogus"}, "unknown argument '--bogus'"},
        {{"--config", "a", "stray"}, "unknown argument 'stray'"},
        {{"--config", "a", "--segmenter", "cnn"}, "--segmenter: 'cnn' is not dnn, gmm or truth"},
        {{"--config", "a", "--frames", "0"}, "--frames: '0' is not a positive whole number"},
        {{"--config", "a", "--frames", "12x"}, "not a positive whole number"},
        {{"--config", "a", "--frames=-3"}, "not a positive whole number"},
        {{"--config", "a", "--check=yes"}, "--check takes no value"},
        {{"--config="}, "--config: an empty value is not allowed"},
    };
    for (const BadCase& c : cases) {
        auto r = parse(c.args);
        ASSERT_FALSE(r) << c.expect;
        EXPECT_NE(std::string(r.error().message()).find(c.expect), std::string::npos) << r.error().message();
    }
}

TEST(CommandLine, FlagsOverrideTheConfiguration) {
    auto c = parse({"--config", "a.toml", "--replay", "scenes/x", "--profile", "inspect", "--segmenter", "truth",
                    "--targets-out", "t.jsonl", "--fast", "--loop"});
    ASSERT_TRUE(c);
    Config config;
    config.camera.source = CameraSourceKind::kV4l2;
    config.camera.paced = true;
    config.pipeline.segmenter = SegmenterKind::kGmm;
    ASSERT_TRUE(applyCommandLine(*c, config));
    EXPECT_EQ(config.camera.source, CameraSourceKind::kReplay);
    EXPECT_EQ(config.camera.replayDir, "scenes/x");
    EXPECT_EQ(config.pipeline.profile, "inspect");
    EXPECT_EQ(config.pipeline.segmenter, SegmenterKind::kTruth);
    EXPECT_EQ(config.output.targetsOut, "t.jsonl");
    EXPECT_FALSE(config.camera.paced);
    EXPECT_TRUE(config.camera.loop);
    EXPECT_STREQ(originOf(config, "camera.replay_dir"), "--replay");
}

}  // namespace
}  // namespace pickline
