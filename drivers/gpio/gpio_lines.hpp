// The three signal lines between pickline and the end-effector controller:
//   trigger  input,  rising edge = "take a frame now" (triggered mode)
//   ready    output, high while pickline is idle and ready for a trigger, low while busy
//   fault    output, high while a fault is active
// One interface, a libgpiod backend (v1 API, Debian 12; chosen when pkg-config finds libgpiod 1.x,
// so a v2 backend can sit beside it) and a fake for tests and for boards without GPIO.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "algorithms/core/error.hpp"

namespace pickline {

struct GpioOptions {
    std::string chip;        // "gpiochip0", "/dev/gpiochip0" or a chip label; empty: no GPIO
    int triggerLine = -1;    // line offsets on the chip; -1: not wired
    int readyLine = -1;
    int faultLine = -1;
    const char* consumer = "pickline";
};

enum class TriggerWait : std::uint8_t { kTriggered, kTimeout };

class GpioLines {
public:
    virtual ~GpioLines() = default;
    virtual Status setReady(bool ready) noexcept = 0;
    virtual Status setFault(bool fault) noexcept = 0;
    // Waits for a rising edge on the trigger line; kTimeout after timeout_ms. Edges that arrived
    // while nobody waited are counted as one trigger.
    virtual Expected<TriggerWait> waitTrigger(int timeout_ms) noexcept = 0;
    virtual bool hasTrigger() const noexcept = 0;
};

// Lines that record what was set and deliver triggers a test injects; also what runs when the
// configuration wires no GPIO (every call succeeds, waitTrigger times out).
class FakeGpioLines final : public GpioLines {
public:
    Status setReady(bool ready) noexcept override {
        ready_ = ready;
        ++readyChanges_;
        return {};
    }
    Status setFault(bool fault) noexcept override {
        fault_ = fault;
        ++faultChanges_;
        return {};
    }
    Expected<TriggerWait> waitTrigger(int) noexcept override {
        if (pendingTriggers_ == 0) return TriggerWait::kTimeout;
        --pendingTriggers_;
        return TriggerWait::kTriggered;
    }
    bool hasTrigger() const noexcept override { return hasTrigger_; }

    void injectTrigger() noexcept { ++pendingTriggers_; }
    void setHasTrigger(bool has) noexcept { hasTrigger_ = has; }
    bool ready() const noexcept { return ready_; }
    bool fault() const noexcept { return fault_; }
    int readyChanges() const noexcept { return readyChanges_; }
    int faultChanges() const noexcept { return faultChanges_; }

private:
    bool ready_ = false;
    bool fault_ = false;
    bool hasTrigger_ = false;
    int pendingTriggers_ = 0;
    int readyChanges_ = 0;
    int faultChanges_ = 0;
};

// libgpiod when built with it and `options.chip` is set; the fake otherwise.
Expected<std::unique_ptr<GpioLines>> openGpioLines(const GpioOptions& options);

// True when this build has a real GPIO backend.
bool gpioBackendAvailable() noexcept;

}  // namespace pickline
