// The link to the end-effector controller: pickline's messages out, the controller's commands in,
// over a serial line, a SocketCAN bus, or a candump-format log where there is no bus.
// Opening may allocate; send() and poll() never do. Every incoming message passes the
// CommandIntake (command_intake.hpp): only valid commands reach the handler, the rest are counted
// and answered.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "algorithms/core/error.hpp"
#include "drivers/link/can_frame.hpp"
#include "firmware/link/command_intake.hpp"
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

class ControllerLink {
public:
    virtual ~ControllerLink() = default;
    virtual const char* name() const noexcept = 0;
    virtual Status send(const pl_message& message) noexcept = 0;
    // Reads what has arrived (waiting at most timeout_ms), calling `handler` per valid command,
    // then sends the answers to the invalid ones (a failed answer counts in sendFailures).
    virtual Status poll(CommandHandler handler, void* context, int timeout_ms) noexcept = 0;
    // Tries to reopen a lost device; a no-op for backends that cannot lose theirs.
    virtual Status reconnect() noexcept { return {}; }
    const LinkStats& stats() const noexcept { return stats_; }

protected:
    // Sends and clears the answers the intake queued during a poll.
    void sendAnswers() noexcept;

    LinkStats stats_;
    CommandIntake intake_;
};

Expected<std::unique_ptr<ControllerLink>> openControllerLink(const LinkOptions& options);

const char* linkBackendName(LinkBackend backend) noexcept;

// One received CAN frame into the protocol decoder, as CanLink does it: extended (29-bit) frames
// are not pickline's and give 0; the result is pl_can_decoder_push's.
int decodeCanFrame(pl_can_decoder& decoder, const CanFrame& in, pl_message& out,
                   std::uint8_t& seq) noexcept;

}  // namespace pickline
