#include "drivers/replay/replay_source.hpp"

#include <time.h>

#include <cstdio>
#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/drivers/replay/replay_fixture.hpp"
#include "tests/support/alloc_guard.hpp"

namespace pickline {
namespace {

using test::TempDir;

// Frame buffers a caller owns, sized from the CameraFormat.
struct FrameStorage {
    explicit FrameStorage(const CameraFormat& f)
        : colour(static_cast<std::size_t>(f.colourWidth * f.colourHeight)),
          depth(static_cast<std::size_t>(f.depthWidth * f.depthHeight)),
          labels(f.labels ? colour.size() : 0),
          instances(f.instances ? colour.size() : 0) {
        frame.colour = ColourView::packed(colour.data(), f.colourWidth, f.colourHeight);
        frame.depth = DepthView::packed(depth.data(), f.depthWidth, f.depthHeight);
        if (f.labels) frame.labels = LabelView::packed(labels.data(), f.colourWidth, f.colourHeight);
        if (f.instances) {
            frame.instances = InstanceView::packed(instances.data(), f.colourWidth, f.colourHeight);
        }
    }
    std::vector<Rgb8> colour;
    std::vector<std::uint16_t> depth;
    std::vector<std::uint8_t> labels;
    std::vector<std::uint16_t> instances;
    RgbdFrame frame;
};

std::int64_t nowUs() {
    timespec ts{};
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return static_cast<std::int64_t>(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000;
}

class ReplaySourceTest : public ::testing::Test {
protected:
    void write() { test::writeReplayFixture(dir_.path(), spec_); }

    // Opens and configures (sizing pass, then the real arena) like the firmware does.
    void openSource(ReplayOptions options = {}) {
        options.maxPngBytes = 1u << 20;
        auto s = ReplaySource::open(dir_.path(), options);
        ASSERT_TRUE(s) << s.error().message();
        source_ = std::move(*s);
        Arena sizing = Arena::sizing();
        ASSERT_TRUE(source_->configure(sizing));
        auto a = Arena::create(sizing.used());
        ASSERT_TRUE(a);
        arena_ = std::make_unique<Arena>(std::move(*a));
        auto f = source_->configure(*arena_);
        ASSERT_TRUE(f) << f.error().message();
        EXPECT_EQ(arena_->used(), sizing.used());
        format_ = *f;
        storage_ = std::make_unique<FrameStorage>(format_);
    }
    GrabResult grab(int timeout_ms = 1000) { return source_->grab(storage_->frame, timeout_ms); }
    std::string framePath(int f, const char* kind) const {
        char name[64];
        std::snprintf(name, sizeof name, "frames/%06d.%s.png", f, kind);
        return dir_.file(name);
    }

    TempDir dir_;
    test::ReplayFixtureSpec spec_;
    std::unique_ptr<ReplaySource> source_;
    std::unique_ptr<Arena> arena_;
    CameraFormat format_;
    std::unique_ptr<FrameStorage> storage_;
};

TEST_F(ReplaySourceTest, GoodFolderDeliversEveryFrameThenEndOfStream) {
    write();
    openSource();
    EXPECT_EQ(format_.colourWidth, spec_.colourWidth);
    EXPECT_EQ(format_.depthHeight, spec_.depthHeight);
    EXPECT_TRUE(format_.labels);
    EXPECT_TRUE(format_.instances);
    EXPECT_NE(std::string(source_->description()).find("5 frames"), std::string::npos);
    for (int f = 0; f < spec_.frames; ++f) {
        SCOPED_TRACE(f);
        const GrabResult r = grab();
        ASSERT_EQ(r.outcome(), GrabOutcome::kFrame) << (r.error() ? r.error()->message() : "");
        const RgbdFrame& frame = storage_->frame;
        EXPECT_EQ(frame.frameId, f);
        EXPECT_EQ(frame.sequence, static_cast<std::uint64_t>(f));
        EXPECT_EQ(frame.colourTimestamp_us, f * spec_.period_us);
        EXPECT_EQ(frame.status, FrameStatus::kOk);
        EXPECT_TRUE(frame.hasLabels);
        EXPECT_EQ(frame.colour.at(3, 2), (Rgb8{24, 16, static_cast<std::uint8_t>(f)}));
        EXPECT_EQ(frame.depth.at(5, 7), test::fixtureDepth_mm(f, 5, 7));
        EXPECT_EQ(frame.labels.at(9, 4), test::fixtureLabel(f, 9, 4));
    }
    EXPECT_EQ(grab().outcome(), GrabOutcome::kEndOfStream);
    EXPECT_EQ(grab().outcome(), GrabOutcome::kEndOfStream);
}

TEST_F(ReplaySourceTest, FolderWithoutTruthHasNoLabelBuffers) {
    spec_.truth = false;
    write();
    openSource();
    EXPECT_FALSE(format_.labels);
    ASSERT_EQ(grab().outcome(), GrabOutcome::kFrame);
    EXPECT_FALSE(storage_->frame.hasLabels);
    EXPECT_TRUE(storage_->frame.labels.empty());
}

TEST_F(ReplaySourceTest, TruthIsDecodedOnlyIntoBuffersTheCallerGives) {
    write();
    openSource();
    storage_->frame.labels = LabelView();
    std::fill(storage_->instances.begin(), storage_->instances.end(), std::uint16_t{0xbeef});
    storage_->frame.instances = InstanceView();
    ASSERT_EQ(grab().outcome(), GrabOutcome::kFrame);
    EXPECT_FALSE(storage_->frame.hasLabels);
    EXPECT_FALSE(storage_->frame.hasInstances);
    EXPECT_EQ(storage_->instances[0], 0xbeef);
}

TEST_F(ReplaySourceTest, LoopWrapsWithRisingTimestamps) {
    spec_.frames = 3;
    write();
    ReplayOptions o;
    o.loop = true;
    openSource(o);
    std::int64_t last = -1;
    for (int i = 0; i < 7; ++i) {
        ASSERT_EQ(grab().outcome(), GrabOutcome::kFrame);
        EXPECT_EQ(storage_->frame.frameId, i % 3);
        EXPECT_GT(storage_->frame.colourTimestamp_us, last);
        last = storage_->frame.colourTimestamp_us;
    }
    // Period = span + one mean interval: frame 0 of the second pass is 3 intervals after frame 0.
    EXPECT_EQ(last, 6 * spec_.period_us);
}

// Each kind of bad file in frame 2 fails that frame, names it and its path; frame 3 still comes.
struct BadFileCase {
    const char* name;
    const char* kind;  // which file of frame 2
    void (*spoil)(const std::string& path);
    const char* expect;
};

void removeFile(const std::string& p) { std::filesystem::remove(p); }
void corrupt(const std::string& p) {
    std::string s = test::readFile(p);
    for (std::size_t i = 40; i < s.size() - 12; ++i) s[i] = static_cast<char>(s[i] ^ 0x5a);
    test::writeTextFile(p, s);
}
void truncateFile(const std::string& p) {
    const std::string s = test::readFile(p);
    test::writeTextFile(p, s.substr(0, s.size() / 2));
}
void garbage(const std::string& p) { test::writeTextFile(p, "this is not a PNG file at all"); }
void wrongSize(const std::string& p) {
    std::vector<std::uint16_t> d(8 * 8, 700);
    ASSERT_TRUE(writePngGrey16(p.c_str(), ConstGrey16View::packed(d.data(), 8, 8)));
}
void wrongDepthFormat(const std::string& p) {
    std::vector<std::uint8_t> d(16 * 12, 7);
    ASSERT_TRUE(writePngGrey8(p.c_str(), ConstLabelView::packed(d.data(), 16, 12)));
}

const BadFileCase kBadFiles[] = {
    {"missing_colour", "colour", removeFile, "No such file"},
    {"missing_labels", "labels", removeFile, "No such file"},
    {"corrupt_colour", "colour", corrupt, "colour.png"},
    {"truncated_depth", "depth", truncateFile, "depth.png"},
    {"garbage_instances", "instances", garbage, "not a readable PNG"},
    {"wrong_size_depth", "depth", wrongSize, "16x12 expected, got 8x8"},
    {"wrong_format_depth", "depth", wrongDepthFormat, "16-bit grey expected, got 8-bit grey"},
};

TEST_F(ReplaySourceTest, EachKindOfBadFileFailsOnlyItsFrame) {
    for (const BadFileCase& c : kBadFiles) {
        SCOPED_TRACE(c.name);
        write();
        c.spoil(framePath(2, c.kind));
        openSource();
        ASSERT_EQ(grab().outcome(), GrabOutcome::kFrame);
        ASSERT_EQ(grab().outcome(), GrabOutcome::kFrame);
        const GrabResult bad = grab();
        ASSERT_EQ(bad.outcome(), GrabOutcome::kError);
        ASSERT_NE(bad.error(), nullptr);
        const std::string message = bad.error()->message();
        EXPECT_EQ(message.rfind("frame 2: ", 0), 0u) << message;
        EXPECT_NE(message.find(framePath(2, c.kind)), std::string::npos) << message;
        EXPECT_NE(message.find(c.expect), std::string::npos) << message;
        EXPECT_EQ(storage_->frame.frameId, 2);
        EXPECT_EQ(storage_->frame.status, FrameStatus::kError);
        EXPECT_EQ(storage_->frame.colourTimestamp_us, 2 * spec_.period_us);
        const GrabResult next = grab();
        EXPECT_EQ(next.outcome(), GrabOutcome::kFrame) << (next.error() ? next.error()->message() : "");
        EXPECT_EQ(storage_->frame.frameId, 3);
        EXPECT_EQ(storage_->frame.status, FrameStatus::kOk);
    }
}

TEST_F(ReplaySourceTest, OpenFailsOnBadMetadata) {
    write();
    std::filesystem::remove(dir_.file("calibration.json"));
    auto s = ReplaySource::open(dir_.path(), {});
    ASSERT_FALSE(s);
    EXPECT_NE(std::string(s.error().message()).find("calibration.json"), std::string::npos);
    TempDir empty;
    EXPECT_FALSE(ReplaySource::open(empty.path(), {}));
}

TEST_F(ReplaySourceTest, GrabBeforeConfigureAndWrongBuffersAreErrors) {
    write();
    auto s = ReplaySource::open(dir_.path(), {});
    ASSERT_TRUE(s);
    RgbdFrame frame;
    EXPECT_EQ((*s)->grab(frame, 0).outcome(), GrabOutcome::kError);
    openSource();
    RgbdFrame small;
    std::vector<Rgb8> px(4);
    small.colour = ColourView::packed(px.data(), 2, 2);
    const GrabResult r = source_->grab(small, 0);
    ASSERT_EQ(r.outcome(), GrabOutcome::kError);
    EXPECT_NE(std::string(r.error()->message()).find("do not match"), std::string::npos);
}

TEST_F(ReplaySourceTest, PacedModeFollowsTheClock) {
    spec_.frames = 6;
    spec_.period_us = 20000;
    write();
    ReplayOptions o;
    o.paced = true;
    openSource(o);
    const std::int64_t start = nowUs();
    for (int f = 0; f < spec_.frames; ++f) {
        ASSERT_EQ(grab().outcome(), GrabOutcome::kFrame);
        const std::int64_t since = nowUs() - start;
        // Never early; late by at most a generous scheduling bound on a loaded 2-core machine.
        EXPECT_GE(since, f * spec_.period_us - 1000) << "frame " << f;
        EXPECT_LT(since, f * spec_.period_us + 150000) << "frame " << f;
    }
    // The fast mode, for contrast, does not wait.
    ReplayOptions fast;
    openSource(fast);
    const std::int64_t fastStart = nowUs();
    for (int f = 0; f < spec_.frames; ++f) ASSERT_EQ(grab().outcome(), GrabOutcome::kFrame);
    EXPECT_LT(nowUs() - fastStart, 5 * spec_.period_us);
}

TEST_F(ReplaySourceTest, PacedGrabTimesOutWhenTheNextFrameIsFarAway) {
    spec_.frames = 2;
    spec_.period_us = 400000;
    write();
    ReplayOptions o;
    o.paced = true;
    openSource(o);
    ASSERT_EQ(grab(50).outcome(), GrabOutcome::kFrame);
    const std::int64_t t0 = nowUs();
    EXPECT_EQ(grab(50).outcome(), GrabOutcome::kTimeout);
    const std::int64_t waited = nowUs() - t0;
    EXPECT_GE(waited, 49000);
    EXPECT_LT(waited, 300000);
    EXPECT_EQ(storage_->frame.frameId, 0);  // untouched by the timeout
    EXPECT_EQ(grab(1000).outcome(), GrabOutcome::kFrame);
    EXPECT_EQ(storage_->frame.frameId, 1);
    EXPECT_GE(nowUs() - t0, 300000);
}

TEST_F(ReplaySourceTest, ManyFramesAfterWarmUpAllocateNothing) {
    write();
    corrupt(framePath(3, "depth"));  // error frames must not allocate either
    ReplayOptions o;
    o.loop = true;
    openSource(o);
    for (int i = 0; i < spec_.frames; ++i) grab();
    int frames = 0;
    int errors = 0;
    test::AllocationGuard guard;
    for (int i = 0; i < 400; ++i) {
        const GrabResult r = grab();
        frames += r.outcome() == GrabOutcome::kFrame;
        errors += r.outcome() == GrabOutcome::kError;
    }
    EXPECT_EQ(guard.total(), 0u);
    EXPECT_EQ(frames, 320);
    EXPECT_EQ(errors, 80);
}

// A looped replay keeps its decoded frames: later passes are copies, pixel for pixel the same,
// and a file spoiled after the first pass no longer matters for a cached frame.
TEST_F(ReplaySourceTest, LoopedFramesComeFromTheCacheUnchanged) {
    spec_.frames = 3;
    write();
    ReplayOptions o;
    o.loop = true;
    o.cacheBytes = 1u << 20;
    openSource(o);
    storage_->frame.instances = InstanceView();  // as the frame ring: truth instances are not cached
    EXPECT_EQ(source_->cacheSlots(), 3u);
    std::vector<std::vector<Rgb8>> colour;
    std::vector<std::vector<std::uint16_t>> depth;
    std::vector<std::vector<std::uint8_t>> labels;
    for (int i = 0; i < 3; ++i) {
        ASSERT_EQ(grab().outcome(), GrabOutcome::kFrame);
        colour.push_back(storage_->colour);
        depth.push_back(storage_->depth);
        labels.push_back(storage_->labels);
    }
    EXPECT_EQ(source_->cacheHits(), 0u);
    std::filesystem::remove(framePath(1, "colour"));
    for (int i = 0; i < 6; ++i) {
        std::fill(storage_->colour.begin(), storage_->colour.end(), Rgb8{1, 2, 3});
        std::fill(storage_->depth.begin(), storage_->depth.end(), 7);
        std::fill(storage_->labels.begin(), storage_->labels.end(), 9);
        ASSERT_EQ(grab().outcome(), GrabOutcome::kFrame) << i;
        EXPECT_EQ(storage_->frame.frameId, i % 3);
        EXPECT_TRUE(storage_->colour == colour[static_cast<std::size_t>(i % 3)]);
        EXPECT_TRUE(storage_->depth == depth[static_cast<std::size_t>(i % 3)]);
        EXPECT_TRUE(storage_->labels == labels[static_cast<std::size_t>(i % 3)]);
        EXPECT_TRUE(storage_->frame.hasLabels);
    }
    EXPECT_EQ(source_->cacheHits(), 6u);
    char stats[256];
    ASSERT_GT(source_->formatStats(stats, sizeof stats), 0u);
    EXPECT_NE(std::string(stats).find("3 of 3 frames kept"), std::string::npos) << stats;
}

// The bound holds: room for one frame caches frame 0 only; the rest are decoded every pass, and a
// frame that failed is not kept (it fails again, as the file says).
TEST_F(ReplaySourceTest, CacheKeepsOnlyWhatItsBoundHolds) {
    spec_.frames = 3;
    write();
    corrupt(framePath(0, "depth"));
    const std::size_t entry = static_cast<std::size_t>(spec_.colourWidth * spec_.colourHeight) * 4 +
                              static_cast<std::size_t>(spec_.depthWidth * spec_.depthHeight) * 2;
    ReplayOptions o;
    o.loop = true;
    o.cacheBytes = entry + entry / 2;
    openSource(o);
    storage_->frame.instances = InstanceView();
    EXPECT_EQ(source_->cacheSlots(), 1u);
    for (int pass = 0; pass < 3; ++pass) {
        EXPECT_EQ(grab().outcome(), GrabOutcome::kError) << pass;  // frame 0, corrupt every time
        EXPECT_EQ(grab().outcome(), GrabOutcome::kFrame);
        EXPECT_EQ(grab().outcome(), GrabOutcome::kFrame);
    }
    EXPECT_EQ(source_->cacheHits(), 0u);

    // Without loop there is no cache, whatever the bound.
    o.loop = false;
    o.cacheBytes = 1u << 20;
    openSource(o);
    EXPECT_EQ(source_->cacheSlots(), 0u);
}

}  // namespace
}  // namespace pickline
