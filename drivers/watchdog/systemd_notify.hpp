// The systemd notification protocol (sd_notify) without libsystemd: one datagram to the socket
// named by $NOTIFY_SOCKET. READY=1 once start-up is done, WATCHDOG=1 from the frame loop, STATUS=
// lines for `systemctl status`. Outside systemd (no NOTIFY_SOCKET) every call is a no-op.
#pragma once

#include <cstdint>

#include "algorithms/core/error.hpp"

namespace pickline {

class SystemdNotifier {
public:
    SystemdNotifier() noexcept = default;
    ~SystemdNotifier();
    SystemdNotifier(const SystemdNotifier&) = delete;
    SystemdNotifier& operator=(const SystemdNotifier&) = delete;

    // Reads NOTIFY_SOCKET and WATCHDOG_USEC from the environment (start-up only).
    Status open() noexcept;
    bool active() const noexcept { return fd_ >= 0; }
    // The interval at which the watchdog must be fed (half systemd's WatchdogSec), 0 when off.
    std::int64_t watchdogInterval_us() const noexcept { return watchdog_us_ / 2; }

    Status ready() noexcept { return send("READY=1"); }
    Status feedWatchdog() noexcept { return send("WATCHDOG=1"); }
    Status stopping() noexcept { return send("STOPPING=1"); }
    // WATCHDOG=1 when none was sent for watchdogInterval_us() (now_ns: CLOCK_MONOTONIC), for a
    // loop that calls it every iteration; true when it sent one. No-op (false) without a watchdog.
    bool feedIfDue(std::int64_t now_ns) noexcept;
    // "STATUS=<text>"; text is truncated to fit one datagram of 256 bytes.
    Status status(const char* text) noexcept;
    Status send(const char* message) noexcept;

private:
    int fd_ = -1;
    char path_[108] = {};
    unsigned pathLength_ = 0;
    std::int64_t watchdog_us_ = 0;
    std::int64_t nextFeed_ns_ = 0;
};

}  // namespace pickline
