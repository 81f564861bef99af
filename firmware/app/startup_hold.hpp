// What `pickline --wait-for-fix` does when start-up fails on the configuration or a model file (a
// board's service runs it so; board/systemd/pickline.service): instead of exiting into a restart
// loop, pickline tells the controller why and waits for the cause to go.
//
//   - FAULT with the code (CONFIG or MODEL, error level) and the reason on the console;
//   - the fault line high, the ready line low;
//   - HEARTBEAT every heartbeat_ms in state `fault` with the code, so the controller sees a live
//     pickline that cannot work;
//   - commands answered: PING OK, everything else REFUSED (there are no frames to act on);
//   - start-up tried again every retry_ms; a new reason goes to the console once.
//
// When an attempt succeeds, the fault clears itself: FAULT with active = 0 (detail: attempts made),
// a console line, the fault line low; the caller then starts for real. Start-up code: may
// allocate; never runs beside the frame loop.
#pragma once

#include <atomic>
#include <cstdint>

#include "algorithms/core/error.hpp"
#include "drivers/gpio/gpio_lines.hpp"
#include "drivers/watchdog/systemd_notify.hpp"
#include "firmware/link/controller_link.hpp"

namespace pickline {

struct StartupHoldOptions {
    ControllerLink* link = nullptr;  // borrowed; null: console and fault line only
    GpioLines* gpio = nullptr;       // borrowed; null: none
    // systemd (borrowed; null: none): READY=1 and the reason as STATUS= when the hold begins (the
    // service is up, serving its fault), WATCHDOG=1 while it waits.
    SystemdNotifier* notifier = nullptr;
    int consoleFd = -1;
    int heartbeat_ms = 1000;
    int retry_ms = 2000;
    int poll_ms = 50;                // the longest one wait for commands takes
};

struct StartupHoldCounts {
    std::uint64_t attempts = 0;     // start-ups tried again
    std::uint64_t heartbeats = 0;
    std::uint64_t pings = 0;        // PINGs answered OK
    std::uint64_t refused = 0;      // other commands answered REFUSED
};

class StartupHold {
public:
    // Tries start-up again: an error keeps the hold going, success ends it.
    using Attempt = Status (*)(void* context);

    explicit StartupHold(const StartupHoldOptions& options) noexcept : options_(options) {}

    // Holds with `code` for `why` until `attempt` succeeds (returns OK) or `stop` is set (returns
    // the last error).
    Status hold(std::uint16_t code, const Error& why, Attempt attempt, void* context,
                const std::atomic<bool>& stop) noexcept;
    const StartupHoldCounts& counts() const noexcept { return counts_; }

private:
    static void onCommand(void* self, const pl_command& command, std::uint8_t seq);
    void send(const pl_message& message) noexcept;
    void say(const char* format, ...) noexcept __attribute__((format(printf, 2, 3)));

    StartupHoldOptions options_;
    StartupHoldCounts counts_;
};

}  // namespace pickline
