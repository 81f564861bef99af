// The per-frame loop, as two halves that two threads drive (pickline_app.cpp), or one test:
//
//   captureStep()  capture thread: grab into the slot it owns, hand it over for an empty one.
//   processStep()  pipeline thread: take a filled slot, run the profile, write the targets line,
//                  the console line and the profiler samples, give the slot back.
//
// Neither allocates, throws or takes a lock after configure(). When the ring is full the capture
// either drops the frame it just grabbed (dropWhenFull: a live camera, or paced replay, which
// behave like a camera that keeps its rate) or keeps it and waits for a slot (replay as fast as
// possible, where every frame should be scored). Dropped frames are counted and reported.
#pragma once

#include <atomic>
#include <cstdint>
#include <span>

#include "algorithms/segmentation/segmenter.hpp"
#include "drivers/camera/camera_source.hpp"
#include "firmware/link/controller_link.hpp"
#include "firmware/app/frame_ring.hpp"
#include "firmware/app/frame_targets.hpp"
#include "firmware/app/profile.hpp"
#include "firmware/app/stage_profiler.hpp"
#include "firmware/app/stage_timer.hpp"
#include "firmware/config/config.hpp"

namespace pickline {

struct FrameLoopOptions {
    SegmenterKind segmenter = SegmenterKind::kTruth;
    // The segmenter that makes each frame's label map (borrowed; null with `truth`, or when the
    // profile reads no labels).
    Segmenter* segmenterImpl = nullptr;
    bool dropWhenFull = true;       // see the header comment
    int ringSlots = 4;              // limits.frame_ring
    int maxLines = 32;              // limits: sizes of the target lists
    int maxFruits = 256;
    int maxBunches = 64;
    int reportEvery = 1;            // console line every N processed frames; 0: none
    int consoleFd = -1;             // where console lines go; -1: nowhere
    int targetsFd = -1;             // where targets lines go; -1: nowhere
    std::uint64_t maxFrames = 0;    // capture stops after this many frames handed over; 0: never
    // Where each frame's targets go besides the targets file: the end-effector controller
    // (borrowed; null: nowhere). Camera-frame messages, and base-frame ones too when
    // baseFromCamera is set.
    ControllerLink* link = nullptr;
    const RigidTransform* baseFromCamera = nullptr;
    std::uint8_t profileId = 0;     // pl_profile of the running profile, for FRAME messages
};

enum class CaptureStep : std::uint8_t {
    kHandedOver,      // a frame (good or failed) went to the pipeline
    kDropped,         // a frame was grabbed but the ring was full
    kWaitingForSlot,  // the frame is kept; call again once the pipeline frees a slot
    kTimeout,         // the source had no frame in time
    kEndOfStream,     // the source ended, or maxFrames were handed over
};

class FrameLoop {
public:
    FrameLoop() = default;
    FrameLoop(const FrameLoop&) = delete;
    FrameLoop& operator=(const FrameLoop&) = delete;

    // Configures the source, the ring, the profile, the target lists, the line buffers and the
    // profiler from `arena`. Run on a sizing arena first, then on the real one.
    Status configure(const Config& config, const FrameLoopOptions& options, CameraSource& source,
                     Profile& profile, Arena& arena);

    CaptureStep captureStep(int timeout_ms) noexcept;   // capture thread only
    bool processStep() noexcept;                        // pipeline thread only; false: nothing waits
    // At shutdown (capture thread): a frame kept while waiting for a slot counts as dropped.
    void abandonPending() noexcept;

    FrameCounts counts() const noexcept;
    std::uint64_t timeouts() const noexcept { return timeouts_.load(std::memory_order_relaxed); }
    std::uint64_t writeFailures() const noexcept { return writeFailures_; }
    const StageProfiler& profiler() const noexcept { return profiler_; }
    const CameraFormat& format() const noexcept { return format_; }
    const FrameRing& ring() const noexcept { return ring_; }
    // The last targets line written (for tests), without its newline.
    std::span<const char> lastTargetsLine() const noexcept { return {lineBuffer_.data(), lastLineBytes_}; }

private:
    const char* segmentFrame(const RgbdFrame& frame, ConstLabelView& labels) noexcept;
    void writeLines(const FrameSlot& slot, const char* error) noexcept;
    void sendToController(const FrameSlot& slot, const char* error) noexcept;
    void writeConsole(const FrameSlot& slot, const char* error) noexcept;
    void writeAll(int fd, const char* data, std::size_t size) noexcept;

    FrameLoopOptions options_;
    CameraSource* source_ = nullptr;
    Profile* profile_ = nullptr;
    CameraFormat format_;
    FrameRing ring_;
    FrameTargets targets_;
    StageTimer timer_;
    StageProfiler profiler_;
    std::span<std::uint8_t> predicted_;
    Status segmentStatus_;               // keeps the last segmenter error's message alive  // the segmenter's label map, colour resolution
    std::span<char> lineBuffer_;
    std::size_t lastLineBytes_ = 0;
    char console_[1024] = {};

    // Capture thread.
    std::uint32_t current_ = 0;   // the slot the capture owns
    bool pending_ = false;        // current_ holds a grabbed frame not yet handed over
    std::uint64_t handedOver_ = 0;
    std::atomic<std::uint64_t> captured_{0};
    std::atomic<std::uint64_t> dropped_{0};
    std::atomic<std::uint64_t> timeouts_{0};
    // Pipeline thread.
    std::atomic<std::uint64_t> processed_{0};
    std::atomic<std::uint64_t> errors_{0};
    std::uint64_t writeFailures_ = 0;
};

}  // namespace pickline
