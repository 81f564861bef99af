#include "firmware/link/controller_link.hpp"

#include <pty.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "drivers/link/candump_log.hpp"
#include "drivers/link/serial_port.hpp"
#include "tests/support/alloc_guard.hpp"

namespace pickline {
namespace {

pl_message heartbeat(std::uint32_t frames) {
    pl_message m{};
    m.type = PL_MSG_HEARTBEAT;
    m.u.heartbeat = {1000u, PL_STATE_RUNNING, PL_PROFILE_LITCHI_BRANCH, frames, PL_FAULT_NONE, frames, 0u, 0u, 0u};
    return m;
}

std::vector<std::uint8_t> commandFrame(std::uint8_t code, std::uint16_t token, std::uint8_t arg = 0) {
    pl_message m{};
    m.type = PL_MSG_COMMAND;
    m.u.command = {code, arg, token, 0};
    std::vector<std::uint8_t> out(PL_SERIAL_MAX_FRAME);
    const int n = pl_serial_encode(&m, 1, out.data(), out.size());
    out.resize(static_cast<std::size_t>(n));
    return out;
}

struct Controller {
    int master = -1;
    int slave = -1;
    std::string slaveName;
    SerialPort port;
    Controller() {
        char name[256];
        EXPECT_EQ(::openpty(&master, &slave, name, nullptr, nullptr), 0);
        slaveName = name;
        auto p = SerialPort::adopt(master, 115200, "controller");
        EXPECT_TRUE(p);
        port = std::move(*p);
    }
    ~Controller() {
        if (slave >= 0) ::close(slave);
    }
};

struct Received {
    std::vector<pl_command> commands;
};

void collect(void* ctx, const pl_command& c, std::uint8_t) { static_cast<Received*>(ctx)->commands.push_back(c); }

TEST(SerialLink, MessagesReachTheControllerDecoded) {
    Controller ctl;
    LinkOptions o;
    o.backend = LinkBackend::kSerial;
    o.serialDevice = ctl.slaveName;
    auto link = openControllerLink(o);
    ASSERT_TRUE(link) << link.error().message();
    for (std::uint32_t i = 0; i < 50; ++i) ASSERT_TRUE((*link)->send(heartbeat(i)));
    pl_serial_decoder d;
    pl_serial_decoder_init(&d);
    std::vector<std::uint32_t> got;
    std::array<std::uint8_t, 256> buf{};
    while (got.size() < 50) {
        auto n = ctl.port.read(buf, 500);
        ASSERT_TRUE(n);
        ASSERT_GT(*n, 0u);
        for (std::size_t i = 0; i < *n; ++i) {
            pl_message m{};
            std::uint8_t seq = 0;
            if (pl_serial_decoder_push(&d, buf[i], &m, &seq) == 1) got.push_back(m.u.heartbeat.frames_processed);
        }
    }
    for (std::uint32_t i = 0; i < 50; ++i) EXPECT_EQ(got[i], i);
    EXPECT_EQ((*link)->stats().messagesSent, 50u);
}

TEST(SerialLink, CommandsThroughGarbageAndFloodsAreRecovered) {
    Controller ctl;
    LinkOptions o;
    o.backend = LinkBackend::kSerial;
    o.serialDevice = ctl.slaveName;
    auto link = openControllerLink(o);
    ASSERT_TRUE(link);
    std::vector<std::uint8_t> stream;
    auto a = commandFrame(PL_CMD_TRIGGER, 1);
    stream.insert(stream.end(), a.begin(), a.end());
    std::vector<std::uint8_t> garbage = {0x13, 0x37, 0x00, 0xFF, 0xFE, 0x00};
    stream.insert(stream.end(), garbage.begin(), garbage.end());
    auto b = commandFrame(PL_CMD_PAUSE, 2);
    b[2] ^= 0x40;  // corrupted: CRC fails
    stream.insert(stream.end(), b.begin(), b.end());
    std::vector<std::uint8_t> flood(3000, 0x55);
    stream.insert(stream.end(), flood.begin(), flood.end());
    stream.push_back(0);
    auto c = commandFrame(PL_CMD_RESUME, 3);
    stream.insert(stream.end(), c.begin(), c.end());
    ASSERT_TRUE(ctl.port.writeAll(stream, 1000));
    Received r;
    for (int i = 0; i < 50 && r.commands.size() < 2; ++i) ASSERT_TRUE((*link)->poll(collect, &r, 50));
    ASSERT_EQ(r.commands.size(), 2u);
    EXPECT_EQ(r.commands[0].command, PL_CMD_TRIGGER);
    EXPECT_EQ(r.commands[1].command, PL_CMD_RESUME);
    EXPECT_EQ(r.commands[1].token, 3);
    EXPECT_GE((*link)->stats().receiveErrors, 3u);
}

TEST(SerialLink, RefusedCommandsAreAnsweredOverTheLine) {
    Controller ctl;
    LinkOptions o;
    o.backend = LinkBackend::kSerial;
    o.serialDevice = ctl.slaveName;
    auto link = openControllerLink(o);
    ASSERT_TRUE(link);
    std::vector<std::uint8_t> stream;
    for (const auto& f : {commandFrame(0x42, 7), commandFrame(PL_CMD_SELECT_PROFILE, 8, 200),
                          commandFrame(PL_CMD_PING, 9)}) {
        stream.insert(stream.end(), f.begin(), f.end());
    }
    ASSERT_TRUE(ctl.port.writeAll(stream, 1000));
    Received r;
    for (int i = 0; i < 50 && r.commands.size() < 1; ++i) ASSERT_TRUE((*link)->poll(collect, &r, 50));
    ASSERT_EQ(r.commands.size(), 1u);  // only the valid PING reaches the handler
    EXPECT_EQ(r.commands[0].token, 9);
    EXPECT_EQ((*link)->stats().commandsRejected, 2u);
    // The controller reads two ACKs with the refused tokens and the reasons.
    pl_serial_decoder d;
    pl_serial_decoder_init(&d);
    std::vector<pl_ack> acks;
    std::array<std::uint8_t, 256> buf{};
    for (int tries = 0; tries < 20 && acks.size() < 2; ++tries) {
        auto n = ctl.port.read(buf, 200);
        ASSERT_TRUE(n);
        for (std::size_t i = 0; i < *n; ++i) {
            pl_message m{};
            std::uint8_t seq = 0;
            if (pl_serial_decoder_push(&d, buf[i], &m, &seq) == 1 && m.type == PL_MSG_ACK) acks.push_back(m.u.ack);
        }
    }
    ASSERT_EQ(acks.size(), 2u);
    EXPECT_EQ(acks[0].token, 7);
    EXPECT_EQ(acks[0].result, PL_ACK_UNKNOWN_COMMAND);
    EXPECT_EQ(acks[1].token, 8);
    EXPECT_EQ(acks[1].result, PL_ACK_BAD_ARGUMENT);
}

TEST(CommandIntake, AnswersAreBoundedPerPoll) {
    CommandIntake intake;
    LinkStats stats;
    int handled = 0;
    auto handler = [](void* ctx, const pl_command&, std::uint8_t) { ++*static_cast<int*>(ctx); };
    pl_message bad{};
    bad.type = PL_MSG_COMMAND;
    bad.u.command = {0x99, 0, 1, 0};
    for (int i = 0; i < 10; ++i) intake.take(1, bad, 0, handler, &handled, stats);
    intake.take(PL_E_CRC, pl_message{}, 0, handler, &handled, stats);
    pl_message ping{};
    ping.type = PL_MSG_COMMAND;
    ping.u.command = {PL_CMD_PING, 0, 2, 0};
    intake.take(1, ping, 0, handler, &handled, stats);
    pl_message notACommand{};
    notACommand.type = PL_MSG_FRAME;  // the controller never sends these
    intake.take(1, notACommand, 0, handler, &handled, stats);
    intake.take(0, ping, 0, handler, &handled, stats);  // nothing decoded yet: ignored
    EXPECT_EQ(handled, 1);
    EXPECT_EQ(stats.commandsReceived, 1u);
    EXPECT_EQ(stats.commandsRejected, 10u);
    EXPECT_EQ(stats.receiveErrors, 2u);
    EXPECT_EQ(intake.answers().size(), CommandIntake::kMaxAnswers);
    EXPECT_EQ(stats.answersDropped, 10u - CommandIntake::kMaxAnswers + 2u);  // the faults found no room either
    intake.clearAnswers();
    intake.take(PL_E_FRAMING, pl_message{}, 0, handler, &handled, stats);
    intake.take(PL_E_CRC, pl_message{}, 0, handler, &handled, stats);
    ASSERT_EQ(intake.answers().size(), 1u);  // one fault per poll, its count brought up to date
    EXPECT_EQ(intake.answers()[0].type, PL_MSG_FAULT);
    EXPECT_EQ(intake.answers()[0].u.fault.code, PL_FAULT_BAD_COMMAND);
    EXPECT_EQ(intake.answers()[0].u.fault.count, 4u);
    EXPECT_EQ(intake.answers()[0].u.fault.detail, static_cast<std::uint16_t>(-PL_E_FRAMING));
}

TEST(SerialLink, SendAndPollDoNotAllocate) {
    Controller ctl;
    LinkOptions o;
    o.backend = LinkBackend::kSerial;
    o.serialDevice = ctl.slaveName;
    auto link = openControllerLink(o);
    ASSERT_TRUE(link);
    Received r;
    r.commands.reserve(16);
    auto cmd = commandFrame(PL_CMD_PING, 9);
    ASSERT_TRUE((*link)->send(heartbeat(0)));
    test::AllocationGuard guard;
    std::array<std::uint8_t, 512> sink{};
    for (int i = 0; i < 200; ++i) {
        ASSERT_TRUE((*link)->send(heartbeat(static_cast<std::uint32_t>(i))));
        ASSERT_TRUE(ctl.port.read(sink, 0));
    }
    ASSERT_TRUE(ctl.port.writeAll(cmd, 100));
    ASSERT_TRUE((*link)->poll(nullptr, nullptr, 50));
    EXPECT_EQ(guard.total(), 0u);
}

TEST(SerialLink, VanishedControllerIsReportedNotFatal) {
    auto* ctl = new Controller();
    LinkOptions o;
    o.backend = LinkBackend::kSerial;
    o.serialDevice = ctl->slaveName;
    auto link = openControllerLink(o);
    ASSERT_TRUE(link);
    delete ctl;  // the controller's end goes away
    auto polled = (*link)->poll(nullptr, nullptr, 50);
    EXPECT_FALSE(polled);
    EXPECT_TRUE((*link)->stats().peerLost);
    EXPECT_FALSE((*link)->reconnect());  // the pty is gone for good; a clear error, no crash
}

TEST(CanLogLink, ClassicAndFdFramesDecodeBack) {
    for (bool fd : {false, true}) {
        const std::string path = testing::TempDir() + "/pickline-link.log";
        LinkOptions o;
        o.backend = LinkBackend::kCanLog;
        o.canLogPath = path;
        o.canFd = fd;
        {
            auto link = openControllerLink(o);
            ASSERT_TRUE(link) << link.error().message();
            for (std::uint32_t i = 0; i < 10; ++i) ASSERT_TRUE((*link)->send(heartbeat(i)));
        }
        std::ifstream in(path);
        std::string line;
        pl_can_decoder d;
        pl_can_decoder_init(&d, PL_CAN_DEFAULT_BASE_ID);
        std::uint32_t next = 0;
        while (std::getline(in, line)) {
            auto rec = parseCandumpLine(line);
            ASSERT_TRUE(rec) << line;
            pl_can_frame f{};
            f.id = rec->frame.id;
            f.fd = rec->frame.fd;
            f.length = rec->frame.length;
            std::memcpy(f.data, rec->frame.data, f.length);
            pl_message m{};
            std::uint8_t seq = 0;
            if (pl_can_decoder_push(&d, &f, &m, &seq) == 1) {
                EXPECT_EQ(m.u.heartbeat.frames_processed, next++);
            }
        }
        EXPECT_EQ(next, 10u);
        std::remove(path.c_str());
    }
}

TEST(ControllerLink, OpenErrorsAreClear) {
    LinkOptions o;
    o.backend = LinkBackend::kSerial;
    o.serialDevice = "/dev/pickline-no-such-port";
    auto s = openControllerLink(o);
    ASSERT_FALSE(s);
    EXPECT_NE(std::string(s.error().message()).find("/dev/pickline-no-such-port"), std::string::npos);
    o.backend = LinkBackend::kCanLog;
    o.canLogPath = "/nonexistent-dir/x.log";
    EXPECT_FALSE(openControllerLink(o));
    o.backend = LinkBackend::kNone;
    auto none = openControllerLink(o);
    ASSERT_TRUE(none);
    EXPECT_TRUE((*none)->send(heartbeat(1)));
}

}  // namespace
}  // namespace pickline
