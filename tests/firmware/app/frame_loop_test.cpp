#include "firmware/app/frame_loop.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "drivers/replay/replay_source.hpp"
#include "firmware/app/profiles/inspect_profile.hpp"
#include "tests/drivers/replay/replay_fixture.hpp"
#include "tests/support/alloc_guard.hpp"

namespace pickline {
namespace {

class FrameLoopTest : public ::testing::Test {
protected:
    void SetUp() override { manifest_ = test::writeReplayFixture(dir_.path(), spec_); }
    void TearDown() override {
        if (targetsFd_ >= 0) ::close(targetsFd_);
        if (consoleFd_ >= 0) ::close(consoleFd_);
    }

    // Start-up as the firmware does it: the sizing pass, one arena, the real configuration.
    void start(bool loop = false) {
        ReplayOptions ro;
        ro.loop = loop;
        ro.maxPngBytes = 1u << 20;
        auto s = ReplaySource::open(dir_.path(), ro);
        ASSERT_TRUE(s) << s.error().message();
        source_ = std::move(*s);
        targetsFd_ = ::open(dir_.file("targets.jsonl").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        consoleFd_ = ::open(dir_.file("console.txt").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        options_.targetsFd = targetsFd_;
        options_.consoleFd = consoleFd_;
        loop_ = std::make_unique<FrameLoop>();
        Arena sizing = Arena::sizing();
        ASSERT_TRUE(loop_->configure(config_, options_, *source_, profile_, sizing));
        auto a = Arena::create(sizing.used());
        ASSERT_TRUE(a);
        arena_ = std::make_unique<Arena>(std::move(*a));
        auto c = loop_->configure(config_, options_, *source_, profile_, *arena_);
        ASSERT_TRUE(c) << c.error().message();
        ASSERT_EQ(arena_->used(), sizing.used());
        arena_->freeze();
    }
    // One thread, in turn: capture until the ring hands a frame over, then process it.
    void runUntilEnd() {
        for (int guard = 0; guard < 10000; ++guard) {
            const CaptureStep step = loop_->captureStep(1000);
            while (loop_->processStep()) {
            }
            if (step == CaptureStep::kEndOfStream) return;
        }
        FAIL() << "the stream never ended";
    }
    std::vector<std::string> targetLines() {
        std::vector<std::string> lines;
        std::istringstream in(test::readFile(dir_.file("targets.jsonl")));
        for (std::string l; std::getline(in, l);) lines.push_back(l);
        return lines;
    }
    std::string framePath(int f, const char* kind) {
        char name[64];
        std::snprintf(name, sizeof name, "frames/%06d.%s.png", f, kind);
        return dir_.file(name);
    }

    test::TempDir dir_;
    test::ReplayFixtureSpec spec_;
    ReplayManifest manifest_;
    Config config_;
    FrameLoopOptions options_;
    InspectProfile profile_;
    std::unique_ptr<ReplaySource> source_;
    std::unique_ptr<FrameLoop> loop_;
    std::unique_ptr<Arena> arena_;
    int targetsFd_ = -1;
    int consoleFd_ = -1;
};

TEST_F(FrameLoopTest, EveryFrameGetsALineAndAConsoleReport) {
    options_.dropWhenFull = false;
    start();
    runUntilEnd();
    const FrameCounts n = loop_->counts();
    EXPECT_EQ(n.captured, 5u);
    EXPECT_EQ(n.processed, 5u);
    EXPECT_EQ(n.errors, 0u);
    EXPECT_EQ(n.dropped, 0u);
    const auto lines = targetLines();
    ASSERT_EQ(lines.size(), 5u);
    for (int f = 0; f < 5; ++f) {
        char head[128];
        std::snprintf(head, sizeof head, "{\"frame\": %d, \"t_us\": %d, \"profile\": \"inspect\", \"status\": \"ok\", "
                      "\"stage_us\": {\"capture\": ", f, f * 33333);
        EXPECT_EQ(lines[static_cast<std::size_t>(f)].rfind(head, 0), 0u) << lines[static_cast<std::size_t>(f)];
        EXPECT_NE(lines[static_cast<std::size_t>(f)].find("\"depth_stats\": "), std::string::npos);
        EXPECT_NE(lines[static_cast<std::size_t>(f)].find("\"label_histogram\": "), std::string::npos);
    }
    const std::string console = test::readFile(dir_.file("console.txt"));
    EXPECT_NE(console.find("frame 4 ok: depth valid"), std::string::npos) << console;
    EXPECT_NE(console.find("| labels background"), std::string::npos) << console;
    EXPECT_NE(console.find("total"), std::string::npos);
    // The profiler saw every stage of every frame.
    const StageProfiler& p = loop_->profiler();
    ASSERT_GE(p.stageCount(), 4);
    for (int i = 0; i < p.stageCount(); ++i) EXPECT_EQ(p.stats(i).count, 5u) << p.stats(i).name;
}

TEST_F(FrameLoopTest, ACorruptFrameIsAnErrorLineAndTheLoopGoesOn) {
    test::writeTextFile(framePath(2, "depth"), "garbage");
    options_.dropWhenFull = false;
    start();
    runUntilEnd();
    const auto lines = targetLines();
    ASSERT_EQ(lines.size(), 5u);
    EXPECT_NE(lines[2].find("\"frame\": 2, \"t_us\": 66666, \"profile\": \"inspect\", \"status\": \"error\", "
                            "\"error\": \"frame 2: "),
              std::string::npos)
        << lines[2];
    EXPECT_NE(lines[2].find("000002.depth.png"), std::string::npos);
    for (int f : {0, 1, 3, 4}) EXPECT_NE(lines[static_cast<std::size_t>(f)].find("\"status\": \"ok\""), std::string::npos);
    EXPECT_EQ(loop_->counts().errors, 1u);
    EXPECT_EQ(loop_->counts().processed, 5u);
}

TEST_F(FrameLoopTest, FullRingDropsOrWaitsAsConfigured) {
    options_.ringSlots = 3;  // capture owns one: two can wait
    options_.dropWhenFull = true;
    start();
    EXPECT_EQ(loop_->captureStep(0), CaptureStep::kHandedOver);
    EXPECT_EQ(loop_->captureStep(0), CaptureStep::kHandedOver);
    EXPECT_EQ(loop_->captureStep(0), CaptureStep::kDropped);
    EXPECT_EQ(loop_->counts().dropped, 1u);
    ASSERT_TRUE(loop_->processStep());
    EXPECT_EQ(loop_->captureStep(0), CaptureStep::kHandedOver);
    while (loop_->processStep()) {
    }
    EXPECT_EQ(loop_->counts().processed, 3u);
    // Frame 2 was dropped: the lines show frames 0, 1, 3.
    const auto lines = targetLines();
    ASSERT_EQ(lines.size(), 3u);
    EXPECT_EQ(lines[2].rfind("{\"frame\": 3,", 0), 0u);

    options_.dropWhenFull = false;
    start();
    EXPECT_EQ(loop_->captureStep(0), CaptureStep::kHandedOver);
    EXPECT_EQ(loop_->captureStep(0), CaptureStep::kHandedOver);
    EXPECT_EQ(loop_->captureStep(0), CaptureStep::kWaitingForSlot);
    EXPECT_EQ(loop_->captureStep(0), CaptureStep::kWaitingForSlot);  // keeps the frame, grabs nothing new
    ASSERT_TRUE(loop_->processStep());
    EXPECT_EQ(loop_->captureStep(0), CaptureStep::kHandedOver);
    EXPECT_EQ(loop_->counts().dropped, 0u);
    EXPECT_EQ(loop_->counts().captured, 3u);
    ASSERT_TRUE(loop_->processStep());                            // frame 1
    EXPECT_EQ(loop_->captureStep(0), CaptureStep::kHandedOver);  // frame 3
    EXPECT_EQ(loop_->captureStep(0), CaptureStep::kWaitingForSlot);  // frame 4 kept
    loop_->abandonPending();  // shutdown: a kept frame is counted, not hidden
    EXPECT_EQ(loop_->counts().dropped, 1u);
}

TEST_F(FrameLoopTest, MaxFramesEndsTheCapture) {
    options_.maxFrames = 3;
    options_.dropWhenFull = false;
    start(/*loop=*/true);
    runUntilEnd();
    EXPECT_EQ(loop_->counts().processed, 3u);
    EXPECT_EQ(targetLines().size(), 3u);
}

TEST_F(FrameLoopTest, ProfileThatNeedsLabelsGetsAnErrorWithoutThem) {
    class NeedsLabels final : public Profile {
    public:
        const char* name() const noexcept override { return "needs_labels"; }
        unsigned outputs() const noexcept override { return kTargetLines; }
        bool needsLabels() const noexcept override { return true; }
        Status configure(const Config&, const Calibration&, Arena&) override { return {}; }
        Status process(const RgbdFrame&, ConstLabelView, FrameTargets&, StageTimer&) noexcept override {
            return {};
        }
    } needs;
    options_.segmenter = SegmenterKind::kGmm;  // segmenter kind without an implementation: no label map
    options_.dropWhenFull = false;
    ReplayOptions ro;
    auto s = ReplaySource::open(dir_.path(), ro);
    ASSERT_TRUE(s);
    FrameLoop loop;
    Arena sizing = Arena::sizing();
    ASSERT_TRUE(loop.configure(config_, options_, **s, needs, sizing));
    auto a = Arena::create(sizing.used());
    ASSERT_TRUE(a);
    ASSERT_TRUE(loop.configure(config_, options_, **s, needs, *a));
    EXPECT_EQ(loop.captureStep(0), CaptureStep::kHandedOver);
    ASSERT_TRUE(loop.processStep());
    const std::string line(loop.lastTargetsLine().data(), loop.lastTargetsLine().size());
    EXPECT_NE(line.find("\"status\": \"error\", \"error\": \"no label map"), std::string::npos) << line;
    EXPECT_NE(line.find("\"lines\": []"), std::string::npos) << line;
}

// A segmenter in front of the profile: its label map is what the profile gets, its time is the
// "segment" stage, and its failure is that frame's error, after which the loop goes on.
TEST_F(FrameLoopTest, TheSegmenterMakesTheLabelMapTheProfileGets) {
    class TwigEverywhere final : public Segmenter {
    public:
        const char* description() const noexcept override { return "twig everywhere"; }
        Status configure(int w, int h, Arena&) override {
            width = w;
            height = h;
            return {};
        }
        Status segment(ConstColourView colour, LabelView labels) noexcept override {
            if (++calls == 2) return PICKLINE_FAIL(ErrorCode::kInvalidArgument, "segmenter refused frame");
            for (int y = 0; y < colour.height(); ++y) {
                for (int x = 0; x < colour.width(); ++x) labels.at(x, y) = kLabelTwig;
            }
            return {};
        }
        int width = 0, height = 0, calls = 0;
    } segmenter;
    class CountsTwig final : public Profile {
    public:
        const char* name() const noexcept override { return "counts_twig"; }
        unsigned outputs() const noexcept override { return kTargetLines; }
        bool needsLabels() const noexcept override { return true; }
        Status configure(const Config&, const Calibration&, Arena&) override { return {}; }
        Status process(const RgbdFrame&, ConstLabelView labels, FrameTargets&, StageTimer&) noexcept override {
            twig = 0;
            for (int y = 0; y < labels.height(); ++y) {
                for (int x = 0; x < labels.width(); ++x) twig += labels.at(x, y) == kLabelTwig ? 1 : 0;
            }
            return {};
        }
        long twig = 0;
    } profile;
    options_.segmenter = SegmenterKind::kGmm;
    options_.segmenterImpl = &segmenter;
    options_.dropWhenFull = false;
    auto s = ReplaySource::open(dir_.path(), {});
    ASSERT_TRUE(s);
    FrameLoop loop;
    Arena sizing = Arena::sizing();
    ASSERT_TRUE(loop.configure(config_, options_, **s, profile, sizing));
    auto a = Arena::create(sizing.used());
    ASSERT_TRUE(a);
    ASSERT_TRUE(loop.configure(config_, options_, **s, profile, *a));
    EXPECT_EQ(segmenter.width, loop.format().colourWidth);
    EXPECT_EQ(segmenter.height, loop.format().colourHeight);

    ASSERT_EQ(loop.captureStep(0), CaptureStep::kHandedOver);
    ASSERT_TRUE(loop.processStep());
    std::string line(loop.lastTargetsLine().data(), loop.lastTargetsLine().size());
    EXPECT_EQ(profile.twig, static_cast<long>(segmenter.width) * segmenter.height);
    EXPECT_NE(line.find("\"segment\": "), std::string::npos) << line;
    EXPECT_NE(line.find("\"status\": \"ok\""), std::string::npos) << line;

    profile.twig = -1;
    ASSERT_EQ(loop.captureStep(0), CaptureStep::kHandedOver);
    ASSERT_TRUE(loop.processStep());
    line.assign(loop.lastTargetsLine().data(), loop.lastTargetsLine().size());
    EXPECT_EQ(profile.twig, -1) << "the profile ran on a frame the segmenter refused";
    EXPECT_NE(line.find("segmenter refused frame"), std::string::npos) << line;

    ASSERT_EQ(loop.captureStep(0), CaptureStep::kHandedOver);
    ASSERT_TRUE(loop.processStep());
    EXPECT_EQ(profile.twig, static_cast<long>(segmenter.width) * segmenter.height);
    EXPECT_EQ(loop.counts().errors, 1u);
}

TEST_F(FrameLoopTest, FramesBiggerThanTheLimitsAreRefusedAtStartUp) {
    config_.limits.maxDepthWidth = 8;
    auto s = ReplaySource::open(dir_.path(), {});
    ASSERT_TRUE(s);
    FrameLoop loop;
    Arena sizing = Arena::sizing();
    auto c = loop.configure(config_, options_, **s, profile_, sizing);
    ASSERT_FALSE(c);
    EXPECT_NE(std::string(c.error().message()).find("exceed limits"), std::string::npos) << c.error().message();
}

// The whole per-frame body: capture (PNG decode) -> ring -> profile -> targets line, console
// line and profiler, with a corrupt frame among them, over 400 frames after a warm-up.
TEST_F(FrameLoopTest, PerFrameLoopAllocatesNothing) {
    test::writeTextFile(framePath(3, "colour"), "garbage");
    options_.dropWhenFull = false;
    start(/*loop=*/true);
    for (int i = 0; i < 10; ++i) {
        loop_->captureStep(1000);
        while (loop_->processStep()) {
        }
    }
    test::AllocationGuard guard;
    int processed = 0;
    while (processed < 400) {
        loop_->captureStep(1000);
        while (loop_->processStep()) ++processed;
    }
    const auto counts = guard.counts();
    EXPECT_EQ(counts.total(), 0u) << "malloc " << counts.malloc << " new " << counts.operatorNew;
    EXPECT_EQ(loop_->counts().errors, 82u);  // frame 3 of every 5, over 410 frames
}

}  // namespace
}  // namespace pickline
