#include "firmware/link/command_intake.hpp"

namespace pickline {

namespace {

std::uint16_t saturate16(std::uint64_t v) noexcept {
    return v > 0xFFFFu ? std::uint16_t{0xFFFFu} : static_cast<std::uint16_t>(v);
}

}  // namespace

void CommandIntake::take(int rc, const pl_message& message, std::uint8_t seq,
                         CommandHandler handler, void* context, LinkStats& stats) noexcept {
    if (rc == 0) return;
    if (rc < 0) {
        broken(rc, stats);
        return;
    }
    if (message.type != PL_MSG_COMMAND) {
        broken(PL_E_TYPE, stats);  // the controller sends commands only
        return;
    }
    const pl_ack_result verdict = pl_command_check(&message.u.command);
    if (verdict != PL_ACK_OK) {
        refuse(message.u.command, verdict, stats);
        return;
    }
    ++stats.commandsReceived;
    if (handler != nullptr) handler(context, message.u.command, seq);
}

void CommandIntake::refuse(const pl_command& command, pl_ack_result result, LinkStats& stats) noexcept {
    ++stats.commandsRejected;
    if (count_ == kMaxAnswers) {
        ++stats.answersDropped;
        return;
    }
    pl_message& a = answers_[count_++];
    a = pl_message{};
    a.type = PL_MSG_ACK;
    a.u.ack.command = command.command;
    a.u.ack.result = static_cast<std::uint8_t>(result);
    a.u.ack.token = command.token;
}

void CommandIntake::broken(int rc, LinkStats& stats) noexcept {
    ++stats.receiveErrors;
    if (faultAt_ != kNoFault) {
        answers_[faultAt_].u.fault.count = saturate16(stats.receiveErrors);  // one fault per poll
        return;
    }
    if (count_ == kMaxAnswers) {
        ++stats.answersDropped;
        return;
    }
    faultAt_ = count_;
    pl_message& f = answers_[count_++];
    f = pl_message{};
    f.type = PL_MSG_FAULT;
    f.u.fault.code = PL_FAULT_BAD_COMMAND;
    f.u.fault.active = 1;
    f.u.fault.severity = 1;  // warning: the link goes on with the next frame
    f.u.fault.count = saturate16(stats.receiveErrors);
    f.u.fault.detail = static_cast<std::uint16_t>(-rc);
}

}  // namespace pickline
