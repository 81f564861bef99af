// The preallocated frames between the capture thread and the pipeline thread.
//
// `slots` frame buffers, sized once from the CameraFormat and carved from the arena, and two
// SPSC queues of slot indices: `filled` (capture -> pipeline) and `empty` (pipeline -> capture).
// The capture side always owns exactly one slot, the one it grabs into; it hands that slot over
// only in exchange for an empty one. So at most slots - 1 frames wait or are being processed.
#pragma once

#include <cstdint>
#include <optional>
#include <span>

#include "algorithms/core/arena.hpp"
#include "algorithms/core/error.hpp"
#include "drivers/camera/camera_source.hpp"
#include "firmware/app/spsc_queue.hpp"

namespace pickline {

struct FrameSlot {
    RgbdFrame frame;                // views into this slot's buffers
    GrabOutcome outcome = GrabOutcome::kFrame;  // kFrame or kError once handed over
    std::optional<Error> error;     // why the grab failed (kError)
    std::int64_t grab_us = 0;       // time spent in grab(): decoding, for replay
    std::int64_t grabbed_ns = 0;    // monotonic time grab() returned (triggers take later frames)
};

struct FrameRingOptions {
    int slots = 4;
    bool labels = false;     // give each slot a truth label buffer
    bool instances = false;  // and a truth instance buffer
};

class FrameRing {
public:
    static constexpr int kMinSlots = 2;   // one capturing, one processing
    static constexpr int kMaxSlots = 64;

    Status configure(const FrameRingOptions& options, const CameraFormat& format, Arena& arena) noexcept;

    FrameSlot& slot(std::uint32_t index) noexcept { return slots_[index]; }
    std::uint32_t slotCount() const noexcept { return static_cast<std::uint32_t>(slots_.size()); }
    // Bytes of pixel memory per slot.
    std::size_t slotBytes() const noexcept { return slotBytes_; }

    SpscIndexQueue& filled() noexcept { return filled_; }
    const SpscIndexQueue& filled() const noexcept { return filled_; }
    SpscIndexQueue& empty() noexcept { return empty_; }

private:
    std::span<FrameSlot> slots_;
    std::size_t slotBytes_ = 0;
    SpscIndexQueue filled_;
    SpscIndexQueue empty_;
};

}  // namespace pickline
