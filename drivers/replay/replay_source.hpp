// A replay folder (REPLAY-FORMAT.md) as a camera: the manifest and calibration are read and
// checked once by open(); each grab() decodes the next frame's PNGs into the caller's frame
// buffers without touching the heap. Paced mode sleeps until each frame's t_us (absolute
// CLOCK_MONOTONIC time, so lateness does not accumulate); fast mode delivers frames at once.
// A missing, corrupt, truncated or wrong-size file fails that frame only, naming the frame and
// the file; the next grab() moves on to the next frame. Truth labels and instances are decoded
// only when the frame has them and the caller's RgbdFrame has a buffer (a non-empty view) for them.
//
// A looped replay of a small folder keeps its decoded frames: with `loop`, configure() carves a
// cache of at most `cacheBytes` from the arena, enough for as many whole frames (colour, depth
// and truth labels) as fit, in manifest order. A frame that decoded once is copied from there on
// its later passes instead of decoding its PNGs again; frames beyond the bound, frames that
// failed to decode, and truth instances (no profile reads them) are decoded every time.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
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
    std::size_t cacheBytes = 0;           // loop: decoded frames kept, at most this many bytes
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
    // Frames the cache holds room for (0 without loop or cache), and grabs served from it.
    std::size_t cacheSlots() const noexcept { return cache_.size(); }
    std::uint64_t cacheHits() const noexcept { return cacheHits_; }
    std::size_t formatStats(char* out, std::size_t size) const noexcept override;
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
    // One decoded frame's pixels, carved from the arena by configure().
    struct CachedFrame {
        std::span<std::uint8_t> colour;
        std::span<std::uint8_t> depth;
        std::span<std::uint8_t> labels;  // empty when the replay has no truth labels
        bool filled = false;
        bool hasLabels = false;
    };
    std::size_t cacheEntryBytes() const noexcept;
    bool fromCache(std::size_t index, RgbdFrame& frame) noexcept;
    void toCache(std::size_t index, const RgbdFrame& frame) noexcept;

    ReplayManifest manifest_;
    Calibration calibration_;
    ReplayOptions options_;
    std::vector<FramePaths> paths_;
    std::string description_;
    CameraFormat format_;
    PngReader reader_;
    bool configured_ = false;
    std::vector<CachedFrame> cache_;  // entry i holds manifest frame i; sized by open()
    std::uint64_t cacheHits_ = 0;

    std::size_t next_ = 0;          // manifest position of the next frame
    std::uint64_t sequence_ = 0;    // grabs delivered (frames and errors)
    std::int64_t loopOffset_us_ = 0;  // added to t_us after each wrap, so time keeps rising
    std::int64_t loopPeriod_us_ = 0;
    std::int64_t start_ns_ = -1;    // monotonic time of the first frame's t_us (paced)
};

}  // namespace pickline
