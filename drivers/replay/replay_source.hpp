// A replay folder (REPLAY-FORMAT.md) as a camera: the manifest and calibration are read and
// checked once by open(); each grab() decodes the next frame's PNGs into the caller's frame
// buffers without touching the heap. Paced mode sleeps until each frame's t_us (absolute
// CLOCK_MONOTONIC time, so lateness does not accumulate); fast mode delivers frames at once.
// A missing, corrupt, truncated or wrong-size file fails that frame only, naming the frame and
// the file; the next grab() moves on to the next frame. Truth labels and instances are decoded
// only when the frame has them and the caller's RgbdFrame has a buffer (a non-empty view) for them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "drivers/camera/camera_source.hpp"
#include "drivers/image_io/png.hpp"
#include "drivers/replay/replay_format.hpp"

namespace pickline {

struct ReplayOptions {
    bool paced = false;                   // sleep to each frame's t_us, else as fast as possible
    bool loop = false;                    // after the last frame start again (t_us keeps rising)
    std::size_t maxPngBytes = 16u << 20;  // largest PNG file the read buffer holds
};

class ReplaySource final : public CameraSource {
public:
    // Reads and validates `dir`/manifest.json and its calibration. Start-up code: allocates.
    static Expected<std::unique_ptr<ReplaySource>> open(const std::string& dir,
                                                        const ReplayOptions& options);

    const char* description() const noexcept override { return description_.c_str(); }
    Expected<CameraFormat> configure(Arena& arena) noexcept override;
    GrabResult grab(RgbdFrame& frame, int timeout_ms) noexcept override;

    const ReplayManifest& manifest() const noexcept { return manifest_; }
    const Calibration& calibration() const noexcept { return calibration_; }

private:
    struct FramePaths {
        std::string colour;  // absolute or relative to the working directory, ready for open()
        std::string depth;
        std::string labels;  // empty: the frame has no truth labels
        std::string instances;
    };

    ReplaySource() = default;
    // Waits until the frame's due time; false (after waiting timeout_ms) when it is not due yet.
    bool waitUntilDue(const ReplayFrameEntry& entry, int timeout_ms) noexcept;
    Status decode(const FramePaths& paths, RgbdFrame& frame) noexcept;

    ReplayManifest manifest_;
    Calibration calibration_;
    ReplayOptions options_;
    std::vector<FramePaths> paths_;
    std::string description_;
    CameraFormat format_;
    PngReader reader_;
    bool configured_ = false;

    std::size_t next_ = 0;          // manifest position of the next frame
    std::uint64_t sequence_ = 0;    // grabs delivered (frames and errors)
    std::int64_t loopOffset_us_ = 0;  // added to t_us after each wrap, so time keeps rising
    std::int64_t loopPeriod_us_ = 0;
    std::int64_t start_ns_ = -1;    // monotonic time of the first frame's t_us (paced)
};

}  // namespace pickline
