// Faults on purpose, for soak runs and tests (`pickline --inject-faults SEED`, docs/soak.md): a
// camera source and a controller link that wrap the real ones and, from a seeded generator, make
// some of their calls fail the way hardware does. The frame loop sees nothing but what a failing
// camera or bus would give it, so the run shows how it reports and recovers.
//
// Camera, per grab, with probability `rate` one of (equally likely):
//   stall    no frame: the grab waits min(timeout, stall_ms) and times out
//   corrupt  the frame is taken from the source and then failed as a corrupt buffer
//   short    the same, as a buffer shorter than the frame (a truncated transfer)
//   vanish   the camera is gone for 1 to 8 grabs (kDevice errors, as a reconnecting V4L2 source
//            gives), then back
// Link, per message, with probability rate / 4: the link refuses 1 to 16 sends, then takes
// messages again.
// Every injected fault is counted by kind (formatStats), so a run can check that each one was
// reported. Neither wrapper allocates after construction.
#pragma once

#include <cstdint>

#include "algorithms/core/random.hpp"
#include "drivers/camera/camera_source.hpp"
#include "firmware/link/controller_link.hpp"

namespace pickline {

struct FaultInjectionOptions {
    std::uint64_t seed = 1;
    double rate = 0.01;  // camera faults per grab; link faults per message are a quarter of it
    int stall_ms = 20;   // longest an injected stall waits (capped by the grab's timeout)
};

struct InjectedCameraFaults {
    std::uint64_t stalls = 0;
    std::uint64_t corrupt = 0;
    std::uint64_t shortFrames = 0;
    std::uint64_t vanishings = 0;    // times the camera went away
    std::uint64_t lostGrabs = 0;     // grabs failed while it was away
    // Frames the loop gets as failed because of an injected fault.
    std::uint64_t failedFrames() const noexcept { return corrupt + shortFrames + lostGrabs; }
};

class FaultyCamera final : public CameraSource {
public:
    FaultyCamera(CameraSource& inner, const FaultInjectionOptions& options) noexcept;
    const char* description() const noexcept override { return inner_.description(); }
    Expected<CameraFormat> configure(Arena& arena) noexcept override;
    GrabResult grab(RgbdFrame& frame, int timeout_ms) noexcept override;
    std::size_t formatStats(char* out, std::size_t size) const noexcept override;
    const InjectedCameraFaults& injected() const noexcept { return injected_; }

private:
    CameraSource& inner_;
    FaultInjectionOptions options_;
    Random random_;
    std::uint32_t goneFor_ = 0;  // grabs left while the camera is away
    std::uint64_t sequence_ = 0;
    InjectedCameraFaults injected_;
};

class FaultyLink final : public ControllerLink {
public:
    FaultyLink(ControllerLink& inner, const FaultInjectionOptions& options) noexcept;
    const char* name() const noexcept override { return inner_.name(); }
    Status send(const pl_message& message) noexcept override;
    Status poll(CommandHandler handler, void* context, int timeout_ms) noexcept override;
    Status reconnect() noexcept override;
    std::uint64_t injectedOutages() const noexcept { return outages_; }
    std::uint64_t injectedFailures() const noexcept { return failures_; }

private:
    void mirror() noexcept;  // the inner link's counters, plus the sends refused here

    ControllerLink& inner_;
    FaultInjectionOptions options_;
    Random random_;
    std::uint32_t refuseFor_ = 0;
    std::uint64_t outages_ = 0;
    std::uint64_t failures_ = 0;
};

}  // namespace pickline
