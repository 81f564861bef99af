// A controller link for frame-loop tests: commands go in through the link's own intake, every
// message pickline sends is kept (capacity reserved, so sending allocates nothing), and sends,
// polls and reconnects can be made to fail as a broken bus or a vanished peer does.
#pragma once

#include <vector>

#include "firmware/link/controller_link.hpp"

namespace pickline::test {

class FakeLink final : public ControllerLink {
public:
    FakeLink() {
        sent.reserve(4096);
        inbox.reserve(64);
    }
    const char* name() const noexcept override { return linkName; }
    Status send(const pl_message& message) noexcept override {
        if (failSends) {
            ++stats_.sendFailures;
            stats_.peerLost = busOff;
            return PICKLINE_FAIL(ErrorCode::kIo, "fake link: write failed%s", busOff ? " (bus-off)" : "");
        }
        stats_.peerLost = false;
        ++stats_.messagesSent;
        if (sent.size() < sent.capacity()) sent.push_back(message);
        return {};
    }
    Status poll(CommandHandler handler, void* context, int) noexcept override {
        ++polls;
        if (peerGone) {
            stats_.peerLost = true;
            return PICKLINE_FAIL(ErrorCode::kDevice, "fake link: the peer hung up");
        }
        for (const pl_command& c : inbox) {
            pl_message m{};
            m.type = PL_MSG_COMMAND;
            m.u.command = c;
            intake_.take(1, m, 0, handler, context, stats_);
        }
        inbox.clear();
        for (int i = 0; i < garbage; ++i) intake_.take(PL_E_CRC, pl_message{}, 0, handler, context, stats_);
        garbage = 0;
        sendAnswers();
        return {};
    }

    void command(std::uint8_t code, std::uint8_t arg, std::uint16_t token, std::uint16_t survey = 0) {
        inbox.push_back(pl_command{code, arg, token, survey});
    }
    std::vector<pl_message> ofType(std::uint8_t type) const {
        std::vector<pl_message> out;
        for (const pl_message& m : sent) {
            if (m.type == type) out.push_back(m);
        }
        return out;
    }
    pl_ack lastAck() const {
        const auto acks = ofType(PL_MSG_ACK);
        return acks.empty() ? pl_ack{0xFF, 0xFF, 0} : acks.back().u.ack;
    }

    Status reconnect() noexcept override {
        ++reconnects;
        if (peerGone) return PICKLINE_FAIL(ErrorCode::kNotFound, "fake link: no peer to reopen");
        stats_.peerLost = false;
        return {};
    }
    // FAULT messages for one code, in order.
    std::vector<pl_fault> faults(std::uint16_t code) const {
        std::vector<pl_fault> out;
        for (const pl_message& m : sent) {
            if (m.type == PL_MSG_FAULT && m.u.fault.code == code) out.push_back(m.u.fault);
        }
        return out;
    }

    std::vector<pl_message> sent;
    std::vector<pl_command> inbox;
    int garbage = 0;
    bool failSends = false;
    bool busOff = false;      // failing sends report the bus off (peerLost), as a CAN link does
    bool peerGone = false;    // poll and reconnect fail, as a serial line whose peer hung up
    const char* linkName = "fake";
    int polls = 0;
    int reconnects = 0;
};

}  // namespace pickline::test
