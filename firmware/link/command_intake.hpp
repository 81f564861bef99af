// What the link does with every message the controller's bytes decode to, before anything else
// sees it: a well-formed command of this protocol version goes to the caller's handler; anything
// else is counted and answered, never acted on —
//   - a command with an unknown code or an argument out of its range (pl_command_check) gets an
//     ACK carrying its token and the reason (PL_ACK_UNKNOWN_COMMAND / PL_ACK_BAD_ARGUMENT);
//   - a broken frame (CRC, framing, length, version, reserved bytes, field values) or a message
//     of a type the controller never sends gets one FAULT PL_FAULT_BAD_COMMAND per poll (detail:
//     the decoder's pl_result, negated; count: receive errors so far).
// Answers are bounded per poll (kMaxAnswers) so that a flood of bad commands cannot keep the
// link writing; the ones beyond are counted in LinkStats::answersDropped. No I/O and no heap:
// the link sends what answers() holds after each read.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "firmware/protocol/pickline_protocol.h"

namespace pickline {

struct LinkStats {
    std::uint64_t messagesSent = 0;
    std::uint64_t sendFailures = 0;    // each also reported as a fault by the caller
    std::uint64_t commandsReceived = 0;  // valid commands handed to the handler
    std::uint64_t commandsRejected = 0;  // well-formed commands refused (unknown code, bad argument)
    std::uint64_t receiveErrors = 0;   // broken frames, and messages the controller must not send
    std::uint64_t answersDropped = 0;  // refusals counted but not answered (kMaxAnswers per poll)
    bool peerLost = false;             // serial peer gone / CAN bus-off
};

// Called for each valid command; `context` is the caller's.
using CommandHandler = void (*)(void* context, const pl_command& command, std::uint8_t seq);

class CommandIntake {
public:
    static constexpr std::size_t kMaxAnswers = 4;

    // One result of pl_serial_decoder_push / pl_can_decoder_push: `rc` 1 with the message in
    // `message`, 0 for nothing yet (ignored), negative for a broken frame.
    void take(int rc, const pl_message& message, std::uint8_t seq, CommandHandler handler,
              void* context, LinkStats& stats) noexcept;

    // Answers queued since clearAnswers(), in arrival order (the fault, if any, where it arose).
    std::span<const pl_message> answers() const noexcept { return {answers_, count_}; }
    void clearAnswers() noexcept {
        count_ = 0;
        faultAt_ = kNoFault;
    }

private:
    static constexpr std::size_t kNoFault = kMaxAnswers;

    void refuse(const pl_command& command, pl_ack_result result, LinkStats& stats) noexcept;
    void broken(int rc, LinkStats& stats) noexcept;

    pl_message answers_[kMaxAnswers] = {};
    std::size_t count_ = 0;
    std::size_t faultAt_ = kNoFault;  // index of the queued fault answer
};

}  // namespace pickline
