// SocketCAN raw socket on a named interface (can0), classic CAN or CAN FD. Send and receive
// report a three-way result: done, would block (bus busy / nothing there), or an error with errno;
// bus-off and error-passive are read from the kernel's error frames and counted.
#pragma once

#include <cstdint>

#include "algorithms/core/error.hpp"
#include "drivers/link/can_frame.hpp"

namespace pickline {

struct CanBusStats {
    std::uint64_t framesSent = 0;
    std::uint64_t framesReceived = 0;
    std::uint64_t sendBusy = 0;      // the interface queue was full
    std::uint64_t errorFrames = 0;
    std::uint64_t busOffEvents = 0;
    bool busOff = false;             // last error frame said bus-off; cleared by a restart frame
};

enum class CanIo : std::uint8_t { kDone, kWouldBlock };

class CanSocket {
public:
    CanSocket() noexcept = default;
    ~CanSocket();
    CanSocket(CanSocket&& other) noexcept;
    CanSocket& operator=(CanSocket&& other) noexcept;
    CanSocket(const CanSocket&) = delete;
    CanSocket& operator=(const CanSocket&) = delete;

    // False when this kernel has no CAN protocol family at all (no vcan, no can module).
    static bool protocolAvailable() noexcept;
    static Expected<CanSocket> open(const char* interface, bool fd) noexcept;

    Expected<CanIo> send(const CanFrame& frame, int timeout_ms) noexcept;
    // Receives one data frame; error frames are folded into stats() and not returned.
    Expected<CanIo> receive(CanFrame& frame, int timeout_ms) noexcept;

    const CanBusStats& stats() const noexcept { return stats_; }
    bool isOpen() const noexcept { return fd_ >= 0; }
    void close() noexcept;

private:
    explicit CanSocket(int fd, bool fdMode) noexcept : fd_(fd), fdMode_(fdMode) {}
    int fd_ = -1;
    bool fdMode_ = false;
    CanBusStats stats_;
};

}  // namespace pickline
