// The V4L2 RGB-D source against an emulated UVC camera (emulated_uvc.hpp): negotiation, buffer
// cycling, pairing, timeouts, corrupt frames, a vanished device and a bad format.
#include "drivers/camera/v4l2_rgbd_source.hpp"

#include <linux/videodev2.h>

#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "drivers/camera/yuyv_to_rgb.hpp"
#include "tests/drivers/camera/emulated_uvc.hpp"
#include "tests/support/alloc_guard.hpp"

namespace pickline {
namespace {

using ::testing::HasSubstr;

constexpr const char* kDepth = "/dev/video0";
constexpr const char* kColour = "/dev/video2";

Calibration calibrationFor(int cw, int ch, int dw, int dh) {
    Calibration c;
    c.colour.intrinsics = Intrinsics{cw, ch, cw * 0.7, cw * 0.7, cw / 2.0, ch / 2.0, {}};
    c.depth.intrinsics = Intrinsics{dw, dh, dw * 0.5, dw * 0.5, dw / 2.0, dh / 2.0, {}};
    c.depth.depthUnit_mm = 1.0;
    return c;
}

// Small D435i modes (424x240 on both nodes) keep the tests quick.
V4l2RgbdOptions smallOptions() {
    V4l2RgbdOptions o;
    o.depthDevice = kDepth;
    o.colourDevice = kColour;
    o.depthWidth = 424;
    o.depthHeight = 240;
    o.colourWidth = 424;
    o.colourHeight = 240;
    o.fps = 30;
    o.bufferCount = 4;
    o.calibration = calibrationFor(424, 240, 424, 240);
    return o;
}

struct FrameBuffers {
    std::vector<Rgb8> colour;
    std::vector<std::uint16_t> depth;
    RgbdFrame frame;

    explicit FrameBuffers(const CameraFormat& f)
        : colour(static_cast<std::size_t>(f.colourWidth * f.colourHeight)),
          depth(static_cast<std::size_t>(f.depthWidth * f.depthHeight)) {
        frame.colour = ColourView::packed(colour.data(), f.colourWidth, f.colourHeight);
        frame.depth = DepthView::packed(depth.data(), f.depthWidth, f.depthHeight);
    }
};

class V4l2RgbdSourceTest : public ::testing::Test {
protected:
    void SetUp() override { devices_.addD435i(kDepth, kColour); }

    Expected<CameraFormat> configure(const V4l2RgbdOptions& o) {
        source_ = std::make_unique<V4l2RgbdSource>(o, devices_, clock_);
        Arena arena = Arena::sizing();  // the source carves nothing
        return source_->configure(arena);
    }
    FrameBuffers& start(const V4l2RgbdOptions& o = smallOptions()) {
        auto format = configure(o);
        EXPECT_TRUE(format.has_value()) << (format ? "" : format.error().message());
        buffers_ = std::make_unique<FrameBuffers>(*format);
        return *buffers_;
    }
    GrabResult grab(int timeout_ms = 200) { return source_->grab(buffers_->frame, timeout_ms); }
    std::string failure(const GrabResult& r) { return r.error() != nullptr ? r.error()->message() : ""; }

    test::FakeCaptureClock clock_;
    test::EmulatedVideoDevices devices_{clock_};
    std::unique_ptr<V4l2RgbdSource> source_;
    std::unique_ptr<FrameBuffers> buffers_;
};

TEST_F(V4l2RgbdSourceTest, NegotiatesTheD435iDefaultModes) {
    V4l2RgbdOptions o = smallOptions();
    o.depthWidth = 848;
    o.depthHeight = 480;
    o.colourWidth = 1280;
    o.colourHeight = 720;
    o.calibration = calibrationFor(1280, 720, 848, 480);
    auto format = configure(o);
    ASSERT_TRUE(format.has_value()) << format.error().message();
    EXPECT_EQ(format->colourWidth, 1280);
    EXPECT_EQ(format->colourHeight, 720);
    EXPECT_EQ(format->depthWidth, 848);
    EXPECT_EQ(format->depthHeight, 480);
    const test::EmulatedNode& d = devices_.node(kDepth);
    const test::EmulatedNode& c = devices_.node(kColour);
    EXPECT_EQ(d.fourcc, V4L2_PIX_FMT_Z16);
    EXPECT_EQ(c.fourcc, V4L2_PIX_FMT_YUYV);
    EXPECT_EQ(d.fps, 30);
    EXPECT_EQ(c.fps, 30);
    // Every buffer mapped and handed to the driver; nothing streams before the first grab.
    EXPECT_EQ(devices_.mappedBuffers(), 8);
    EXPECT_EQ(d.queued.size(), 4u);
    EXPECT_EQ(c.queued.size(), 4u);
    EXPECT_FALSE(d.streaming);
    EXPECT_THAT(source_->description(), HasSubstr("colour /dev/video2 YUYV 1280x720"));
}

TEST_F(V4l2RgbdSourceTest, SizeTheDriverAdjustsIsRefused) {
    V4l2RgbdOptions o = smallOptions();
    o.depthWidth = 1280;  // no such depth mode: uvcvideo answers the nearest, 848x480
    o.depthHeight = 720;
    o.calibration = calibrationFor(424, 240, 1280, 720);
    auto format = configure(o);
    ASSERT_FALSE(format.has_value());
    EXPECT_EQ(format.error().code(), ErrorCode::kFormat);
    EXPECT_THAT(format.error().message(),
                HasSubstr("v4l2 depth /dev/video0: asked for Z16 1280x720, the driver gives Z16 848x480"));
    EXPECT_EQ(devices_.openFds(), 0);  // the failed node is closed again
    EXPECT_EQ(devices_.mappedBuffers(), 0);
}

TEST_F(V4l2RgbdSourceTest, FormatNotOfferedNamesWhatIs) {
    test::EmulatedNode mjpeg;
    mjpeg.modes.push_back({V4L2_PIX_FMT_MJPEG, 424, 240, {30}});
    devices_.add(kColour, mjpeg);
    auto format = configure(smallOptions());
    ASSERT_FALSE(format.has_value());
    EXPECT_EQ(format.error().code(), ErrorCode::kFormat);
    EXPECT_THAT(format.error().message(),
                HasSubstr("v4l2 colour /dev/video2: pixel format YUYV not offered (offers: MJPG)"));
    EXPECT_EQ(devices_.openFds(), 0);
}

TEST_F(V4l2RgbdSourceTest, RateTheModeLacksIsRefused) {
    V4l2RgbdOptions o = smallOptions();
    o.fps = 60;  // the emulated modes have 30, 15 and 6
    o.pairingTolerance_us = 4000;
    auto format = configure(o);
    ASSERT_FALSE(format.has_value());
    EXPECT_THAT(format.error().message(), HasSubstr("asked for 60 fps, the driver gives 1/30 s per frame"));
}

TEST_F(V4l2RgbdSourceTest, MetadataNodeIsNotACaptureNode) {
    test::EmulatedNode metadata;
    metadata.deviceCaps = V4L2_CAP_META_CAPTURE | V4L2_CAP_STREAMING;
    metadata.modes.push_back({V4L2_PIX_FMT_Z16, 424, 240, {30}});
    devices_.add(kDepth, metadata);
    auto format = configure(smallOptions());
    ASSERT_FALSE(format.has_value());
    EXPECT_THAT(format.error().message(), HasSubstr("not a streaming capture node"));
}

TEST_F(V4l2RgbdSourceTest, MissingDeviceKeepsErrno) {
    devices_.node(kDepth).present = false;
    auto format = configure(smallOptions());
    ASSERT_FALSE(format.has_value());
    EXPECT_EQ(format.error().code(), ErrorCode::kDevice);
    EXPECT_EQ(format.error().savedErrno(), ENOENT);
    EXPECT_THAT(format.error().message(), HasSubstr("v4l2 depth /dev/video0: open"));
}

TEST_F(V4l2RgbdSourceTest, CalibrationOfAnotherModeIsRefused) {
    V4l2RgbdOptions o = smallOptions();
    o.calibration = calibrationFor(1280, 720, 848, 480);
    auto format = configure(o);
    ASSERT_FALSE(format.has_value());
    EXPECT_THAT(format.error().message(), HasSubstr("the calibration is for colour 1280x720 and depth 848x480"));
}

TEST_F(V4l2RgbdSourceTest, CyclesTheBufferRingWithoutAllocating) {
    FrameBuffers& b = start();
    test::AllocationGuard guard;
    std::int64_t firstTimestamp = 0;
    std::int64_t lastTimestamp = 0;
    for (int i = 0; i < 40; ++i) {
        const GrabResult r = grab();
        ASSERT_EQ(r.outcome(), GrabOutcome::kFrame) << i << ": " << failure(r);
        EXPECT_EQ(b.frame.status, FrameStatus::kOk);
        EXPECT_EQ(b.frame.frameId, i);
        EXPECT_EQ(b.frame.sequence, static_cast<std::uint64_t>(i));
        const auto seq = static_cast<std::uint32_t>(i);
        EXPECT_EQ(b.frame.depth.at(0, 0), test::EmulatedVideoDevices::depthValue(seq));
        EXPECT_EQ(b.frame.depth.at(423, 239), test::EmulatedVideoDevices::depthValue(seq));
        const auto y = static_cast<std::uint8_t>(16 + seq % 200);
        EXPECT_EQ(b.frame.colour.at(423, 239), yuvToRgb8(y, 128, 128));
        EXPECT_GT(b.frame.depthTimestamp_us, lastTimestamp);
        EXPECT_EQ(b.frame.depthTimestamp_us, b.frame.colourTimestamp_us);
        lastTimestamp = b.frame.depthTimestamp_us;
        if (i == 0) firstTimestamp = lastTimestamp;
        // Both buffers went back to the driver at once.
        EXPECT_EQ(devices_.node(kDepth).userHeld(), 0u);
        EXPECT_EQ(devices_.node(kColour).userHeld(), 0u);
    }
    EXPECT_EQ(guard.total(), 0u);
    EXPECT_EQ(source_->stats().paired, 40u);
    EXPECT_EQ(source_->stats().driverDropsDepth, 0u);
    // The driver timestamps are kept: 39 periods of 1/30 s from the first frame to the last.
    EXPECT_NEAR(static_cast<double>(lastTimestamp - firstTimestamp), 39.0 * 1e6 / 30.0, 1.0);
}

TEST_F(V4l2RgbdSourceTest, Rgb3ColourHonoursTheStride) {
    V4l2RgbdOptions o = smallOptions();
    o.colourFormat = ColourPixelFormat::kRgb24;
    FrameBuffers& b = start(o);
    ASSERT_EQ(grab().outcome(), GrabOutcome::kFrame);
    ASSERT_EQ(grab().outcome(), GrabOutcome::kFrame);
    EXPECT_EQ(devices_.node(kColour).fourcc, V4L2_PIX_FMT_RGB24);
    // Padding bytes (0xEE) past each row must not leak into the image.
    for (int y : {0, 1, 239}) {
        EXPECT_EQ(b.frame.colour.at(0, y), (Rgb8{1, 1, 1})) << y;
        EXPECT_EQ(b.frame.colour.at(423, y), (Rgb8{1, 1, 1})) << y;
    }
}

TEST_F(V4l2RgbdSourceTest, PairsWithinToleranceAndDropsTheOrphans) {
    FrameBuffers& b = start();
    devices_.node(kColour).timestampOffset_us = 3000;  // within the 8 ms tolerance
    ASSERT_EQ(grab().outcome(), GrabOutcome::kFrame);
    EXPECT_EQ(b.frame.colourTimestamp_us - b.frame.depthTimestamp_us, 3000);
    // The colour driver loses a frame: its depth partner has nobody and is dropped, counted.
    devices_.node(kColour).skipNext = 1;
    const GrabResult r = grab();
    ASSERT_EQ(r.outcome(), GrabOutcome::kFrame) << failure(r);
    EXPECT_EQ(b.frame.frameId, 2);  // depth frame 1 had no colour frame
    EXPECT_EQ(source_->stats().unpairedDepth, 1u);
    EXPECT_EQ(source_->stats().driverDropsColour, 1u);
    EXPECT_EQ(source_->stats().driverDropsDepth, 0u);
    char text[400];
    ASSERT_GT(source_->formatStats(text, sizeof text), 0u);
    EXPECT_THAT(text, HasSubstr("unpaired 1 depth / 0 colour, driver drops 0 depth / 1 colour"));
}

TEST_F(V4l2RgbdSourceTest, NoFrameWithinTheTimeoutIsATimeout) {
    start();
    ASSERT_EQ(grab().outcome(), GrabOutcome::kFrame);
    devices_.node(kColour).producing = false;
    const std::int64_t before = clock_.now_ns();
    const GrabResult r = grab(150);
    EXPECT_EQ(r.outcome(), GrabOutcome::kTimeout);
    // Waited the timeout (poll's millisecond rounding aside), not less and not forever.
    EXPECT_GE(clock_.now_ns() - before, 150'000'000);
    EXPECT_LT(clock_.now_ns() - before, 151'000'000);
    EXPECT_EQ(source_->stats().timeouts, 1u);
    devices_.node(kColour).producing = true;
    // The depth frames that came meanwhile have no partner and are dropped; then pairs resume.
    const GrabResult again = grab();
    EXPECT_EQ(again.outcome(), GrabOutcome::kFrame) << failure(again);
    EXPECT_GE(source_->stats().unpairedDepth, 1u);
}

TEST_F(V4l2RgbdSourceTest, CorruptFramesFailAndTheStreamGoesOn) {
    FrameBuffers& b = start();
    devices_.node(kDepth).flagErrorNext = 1;
    GrabResult r = grab();
    ASSERT_EQ(r.outcome(), GrabOutcome::kError);
    EXPECT_EQ(b.frame.status, FrameStatus::kError);
    EXPECT_THAT(failure(r), HasSubstr("v4l2 depth /dev/video0: frame 0 flagged corrupt by the driver"));

    devices_.node(kColour).truncateNext = 1;
    r = grab();
    ASSERT_EQ(r.outcome(), GrabOutcome::kError);
    EXPECT_THAT(failure(r), HasSubstr("v4l2 colour /dev/video2: frame "));
    EXPECT_THAT(failure(r), HasSubstr("(truncated)"));
    r = grab();
    EXPECT_EQ(r.outcome(), GrabOutcome::kFrame) << failure(r);

    devices_.node(kDepth).zeroNext = 1;
    r = grab();
    ASSERT_EQ(r.outcome(), GrabOutcome::kError) << failure(r);
    EXPECT_EQ(b.frame.status, FrameStatus::kError);
    EXPECT_THAT(failure(r), HasSubstr("is all zero"));

    r = grab();
    EXPECT_EQ(r.outcome(), GrabOutcome::kFrame) << failure(r);
    EXPECT_EQ(b.frame.status, FrameStatus::kOk);
    EXPECT_EQ(source_->stats().corrupt, 3u);
    EXPECT_EQ(devices_.node(kDepth).userHeld(), 0u);
    EXPECT_EQ(devices_.node(kColour).userHeld(), 0u);
}

TEST_F(V4l2RgbdSourceTest, VanishedCameraReconnectsWithBackOff) {
    V4l2RgbdOptions o = smallOptions();
    o.reconnectMin_ms = 100;
    o.reconnectMax_ms = 500;
    FrameBuffers& b = start(o);
    ASSERT_EQ(grab().outcome(), GrabOutcome::kFrame);

    devices_.node(kColour).present = false;  // unplugged mid-stream
    GrabResult r = grab();
    ASSERT_EQ(r.outcome(), GrabOutcome::kError);
    EXPECT_EQ(b.frame.status, FrameStatus::kError);
    EXPECT_THAT(failure(r), HasSubstr("camera lost, reconnecting in 100 ms"));
    EXPECT_FALSE(source_->connected());
    EXPECT_EQ(devices_.openFds(), 0);
    EXPECT_EQ(devices_.mappedBuffers(), 0);
    devices_.node(kDepth).present = false;  // the whole camera is gone, as on a USB unplug

    // Each failed attempt doubles the wait, up to the maximum; a grab never waits past its timeout.
    std::vector<int> waits;
    waits.reserve(6);
    test::AllocationGuard guard;
    for (int i = 0; i < 6; ++i) {
        const std::int64_t before = clock_.now_ns();
        r = grab(1000);
        ASSERT_EQ(r.outcome(), GrabOutcome::kError);
        EXPECT_LE(clock_.now_ns() - before, 1'000'000'000);
        waits.push_back(source_->currentBackoff_ms());
    }
    EXPECT_EQ(guard.total(), 0u);
    EXPECT_EQ(waits, (std::vector<int>{200, 400, 500, 500, 500, 500}));
    EXPECT_THAT(failure(r), HasSubstr("v4l2: reconnect failed: v4l2 depth /dev/video0: open"));
    EXPECT_EQ(source_->stats().reconnectFailures, 6u);

    // A short timeout reports the wait instead of sleeping past it.
    r = grab(10);
    EXPECT_EQ(r.outcome(), GrabOutcome::kError);
    EXPECT_THAT(failure(r), HasSubstr("next reconnect attempt in"));

    devices_.node(kDepth).present = true;
    devices_.node(kColour).present = true;
    r = grab(1000);
    ASSERT_EQ(r.outcome(), GrabOutcome::kFrame) << failure(r);
    EXPECT_EQ(b.frame.status, FrameStatus::kOk);
    EXPECT_TRUE(source_->connected());
    EXPECT_EQ(source_->stats().disconnects, 1u);
    EXPECT_EQ(source_->stats().reconnects, 1u);
    EXPECT_EQ(source_->currentBackoff_ms(), 100);
    EXPECT_EQ(devices_.node(kDepth).opens, 2);  // configure, then the one reconnect that worked
    for (int i = 0; i < 5; ++i) EXPECT_EQ(grab().outcome(), GrabOutcome::kFrame);
}

TEST_F(V4l2RgbdSourceTest, GrabBeforeConfigureIsAnError) {
    V4l2RgbdSource source(smallOptions(), devices_, clock_);
    std::vector<Rgb8> colour(424 * 240);
    std::vector<std::uint16_t> depth(424 * 240);
    RgbdFrame frame;
    frame.colour = ColourView::packed(colour.data(), 424, 240);
    frame.depth = DepthView::packed(depth.data(), 424, 240);
    const GrabResult r = source.grab(frame, 10);
    ASSERT_EQ(r.outcome(), GrabOutcome::kError);
    EXPECT_THAT(r.error()->message(), HasSubstr("grab() before configure()"));
}

}  // namespace
}  // namespace pickline
