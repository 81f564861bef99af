// An RGB-D camera of the RealSense D435i class through V4L2: a depth node streaming Z16 and a
// colour node streaming YUYV (converted to RGB8 here) or RGB3, each a V4l2Stream over the same
// VideoDeviceOps. grab() polls both nodes with the caller's timeout, pairs one frame of each by
// driver timestamp (frame_pairing.hpp), copies them into the caller's frame and requeues the
// buffers at once, so the driver always has the rest of the ring to fill.
//
// Faults never end the stream: a frame the driver flags as corrupt, a short buffer or an all-zero
// depth image is a kError frame naming what was wrong; frames that find no partner within the
// tolerance are dropped and counted; a node that vanishes (unplugged, reset) closes both and the
// source reconnects with exponential back-off (min to max, doubling), returning kError with the
// reason meanwhile. After configure() nothing allocates, reconnects included.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "drivers/camera/camera_source.hpp"
#include "drivers/camera/v4l2_stream.hpp"
#include "drivers/camera/video_device_ops.hpp"

namespace pickline {

enum class ColourPixelFormat : std::uint8_t { kYuyv, kRgb24 };

struct V4l2RgbdOptions {
    std::string depthDevice = "/dev/video0";
    std::string colourDevice = "/dev/video2";
    // D435i defaults: 848x480 is its best depth mode, 1280x720 its widest colour mode at 30 fps.
    int depthWidth = 848;
    int depthHeight = 480;
    int colourWidth = 1280;
    int colourHeight = 720;
    int fps = 30;
    ColourPixelFormat colourFormat = ColourPixelFormat::kYuyv;
    int bufferCount = 4;
    std::int64_t pairingTolerance_us = 8000;  // under half a 30 fps period
    int reconnectMin_ms = 100;
    int reconnectMax_ms = 5000;
    double depthUnit_mm = 1.0;                // D435i: 1 mm per Z16 count (its default depth units)
    // The camera pair, from camera.calibration_file; its image sizes must be the ones above.
    Calibration calibration;
};

struct V4l2RgbdStats {
    std::uint64_t paired = 0;            // frames delivered, good or failed
    std::uint64_t unpairedDepth = 0;     // dropped: no colour frame within the tolerance
    std::uint64_t unpairedColour = 0;
    std::uint64_t driverDropsDepth = 0;  // gaps in the driver's sequence numbers
    std::uint64_t driverDropsColour = 0;
    std::uint64_t corrupt = 0;           // flagged, short or all-zero frames
    std::uint64_t timeouts = 0;
    std::uint64_t disconnects = 0;
    std::uint64_t reconnects = 0;        // successful
    std::uint64_t reconnectFailures = 0;
};

class V4l2RgbdSource final : public CameraSource {
public:
    // `ops` and `clock` must outlive the source (the Linux ones are static).
    V4l2RgbdSource(const V4l2RgbdOptions& options, VideoDeviceOps& ops, const CaptureClock& clock);
    V4l2RgbdSource(const V4l2RgbdSource&) = delete;
    V4l2RgbdSource& operator=(const V4l2RgbdSource&) = delete;
    ~V4l2RgbdSource() override = default;

    const char* description() const noexcept override { return description_.c_str(); }
    // Opens and negotiates both nodes (on the sizing pass too: the sizes come from the driver);
    // streaming starts with the first grab(). The source carves nothing from the arena.
    Expected<CameraFormat> configure(Arena& arena) noexcept override;
    GrabResult grab(RgbdFrame& frame, int timeout_ms) noexcept override;
    std::size_t formatStats(char* out, std::size_t size) const noexcept override;

    const V4l2RgbdStats& stats() const noexcept { return stats_; }
    bool connected() const noexcept { return state_ != State::kLost; }
    // The wait before the next reconnect attempt (ms), for tests and reports.
    int currentBackoff_ms() const noexcept { return backoff_ms_; }

private:
    enum class State : std::uint8_t { kUnconfigured, kReady, kStreaming, kLost };
    struct Held {
        bool valid = false;
        V4l2Frame frame;
        std::uint32_t lastSequence = 0;
        bool seenSequence = false;
    };

    Status openBoth() noexcept;
    Status startBoth() noexcept;
    GrabResult lose(RgbdFrame& frame, const Error& reason) noexcept;
    GrabResult failFrame(RgbdFrame& frame, const Error& reason) noexcept;
    // Waits for the next reconnect attempt (at most timeout_ms) and makes it. kFrame: reconnected
    // and the caller goes on to grab in the time left.
    GrabResult reconnect(RgbdFrame& frame, int timeout_ms, std::int64_t deadline_ns) noexcept;
    GrabResult deliver(RgbdFrame& frame) noexcept;
    Status checkFrame(const V4l2Frame& f, const V4l2Stream& s, const char* role) noexcept;
    void release(Held& held, V4l2Stream& stream) noexcept;
    void countSequence(Held& held, std::uint64_t& drops) noexcept;

    V4l2RgbdOptions options_;
    VideoDeviceOps& ops_;
    const CaptureClock& clock_;
    std::string description_;
    CameraFormat format_;
    V4l2Stream depth_;
    V4l2Stream colour_;
    Held depthHeld_;
    Held colourHeld_;
    State state_ = State::kUnconfigured;
    int backoff_ms_ = 0;
    std::int64_t nextAttempt_ns_ = 0;
    std::uint64_t sequence_ = 0;
    V4l2RgbdStats stats_;
};

}  // namespace pickline
