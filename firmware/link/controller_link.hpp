// The link to the end-effector controller: pickline's messages out, the controller's commands in,
// over a serial line, a SocketCAN bus, or a candump-format log where there is no bus.
// Opening may allocate; send() and poll() never do.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "algorithms/core/error.hpp"
#include "firmware/protocol/pickline_protocol.h"

namespace pickline {

enum class LinkBackend : std::uint8_t { kNone, kSerial, kCan, kCanLog };

struct LinkOptions {
    LinkBackend backend = LinkBackend::kNone;
    std::string serialDevice;          // serial
    int serialBaud = 115200;
    std::string canInterface = "can0"; // can; the interface name written in log lines for can-log
    std::string canLogPath;            // can-log: file, or "-" for standard output
    bool canFd = false;                // CAN FD (one frame per message) instead of classic CAN
    std::uint32_t canBaseId = PL_CAN_DEFAULT_BASE_ID;
    int writeTimeout_ms = 20;          // a send that cannot complete in this time fails (counted)
};

struct LinkStats {
    std::uint64_t messagesSent = 0;
    std::uint64_t sendFailures = 0;    // each also reported as a fault by the caller
    std::uint64_t commandsReceived = 0;
    std::uint64_t receiveErrors = 0;   // broken frames from the controller (CRC, framing, values)
    bool peerLost = false;             // serial peer gone / CAN bus-off
};

// Called for each command that arrives; `context` is the caller's.
using CommandHandler = void (*)(void* context, const pl_command& command, std::uint8_t seq);

class ControllerLink {
public:
    virtual ~ControllerLink() = default;
    virtual const char* name() const noexcept = 0;
    virtual Status send(const pl_message& message) noexcept = 0;
    // Reads what has arrived (waiting at most timeout_ms), calling `handler` per command.
    virtual Status poll(CommandHandler handler, void* context, int timeout_ms) noexcept = 0;
    // Tries to reopen a lost device; a no-op for backends that cannot lose theirs.
    virtual Status reconnect() noexcept { return {}; }
    const LinkStats& stats() const noexcept { return stats_; }

protected:
    LinkStats stats_;
};

Expected<std::unique_ptr<ControllerLink>> openControllerLink(const LinkOptions& options);

const char* linkBackendName(LinkBackend backend) noexcept;

}  // namespace pickline
