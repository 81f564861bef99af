// The interface every camera source implements: replay files, V4L2 RGB-D cameras and libcamera
// colour cameras (camera_factory.hpp in firmware/app picks one from the configuration).
//
// libcamera style: configure() once at start-up negotiates the sizes and carves whatever the
// source needs from the arena (it runs twice, on a sizing arena and then on the real one);
// grab() fills a caller-owned RgbdFrame whose views the caller sized from the CameraFormat.
// grab() never allocates or throws; it tells apart a frame, no frame yet (timeout), a failed
// frame (the error, with errno where the OS gave one) and the end of a finite stream.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>

#include "algorithms/core/arena.hpp"
#include "algorithms/core/error.hpp"
#include "drivers/camera/calibration.hpp"
#include "drivers/camera/rgbd_frame.hpp"

namespace pickline {

// What a configured source delivers. Frame buffers must be exactly these sizes.
struct CameraFormat {
    int colourWidth = 0;
    int colourHeight = 0;
    int depthWidth = 0;
    int depthHeight = 0;
    bool labels = false;     // some frames carry truth labels (replay only)
    bool instances = false;  // some frames carry truth instances (replay only)
    Calibration calibration;
};

enum class GrabOutcome : std::uint8_t {
    kFrame,        // the frame is filled (status kOk)
    kTimeout,      // nothing within the timeout; the frame is untouched; try again
    kError,        // this frame failed (status kError, ids and timestamps set); the next may not
    kEndOfStream,  // a finite source (replay without loop) has no more frames
};

const char* grabOutcomeName(GrabOutcome outcome) noexcept;

class GrabResult {
public:
    static GrabResult frame() noexcept { return GrabResult(GrabOutcome::kFrame); }
    static GrabResult timeout() noexcept { return GrabResult(GrabOutcome::kTimeout); }
    static GrabResult endOfStream() noexcept { return GrabResult(GrabOutcome::kEndOfStream); }
    static GrabResult failed(const Error& error) noexcept {
        GrabResult r(GrabOutcome::kError);
        r.error_ = error;
        return r;
    }

    GrabOutcome outcome() const noexcept { return outcome_; }
    // The reason, for kError only; null otherwise.
    const Error* error() const noexcept { return error_ ? &*error_ : nullptr; }

private:
    explicit GrabResult(GrabOutcome outcome) noexcept : outcome_(outcome) {}
    GrabOutcome outcome_;
    std::optional<Error> error_;
};

class CameraSource {
public:
    virtual ~CameraSource() = default;

    // "replay /data/seq1 (paced, loop)"; stable after configure(), for start-up lines.
    virtual const char* description() const noexcept = 0;

    // Negotiates sizes and carves the source's own buffers from `arena`. Called once on a sizing
    // arena, then once on the real arena; must not write through spans of a sizing arena.
    virtual Expected<CameraFormat> configure(Arena& arena) noexcept = 0;

    // Fills `frame` (views sized from the CameraFormat). Waits at most `timeout_ms` for a frame.
    virtual GrabResult grab(RgbdFrame& frame, int timeout_ms) noexcept = 0;

    // One line of the source's own counters (pairing drops, reconnects, ...) into `out`, for the
    // run summary; returns its length, 0 when the source keeps none.
    virtual std::size_t formatStats(char* out, std::size_t size) const noexcept {
        (void)out;
        (void)size;
        return 0;
    }
};

}  // namespace pickline
