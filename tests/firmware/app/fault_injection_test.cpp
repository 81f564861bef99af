// Faults injected into the frame loop through its seams (a scripted camera over a replay, the
// fake controller link, a real serial line over a pseudo-terminal, the fake GPIO lines): the
// camera stalls, stops, gives short or corrupt buffers, vanishes and returns; the link's writes
// fail, the CAN bus goes bus-off, the serial peer hangs up and comes back. For each: a FAULT with
// the fault code goes to the controller, the console says so, the fault line goes high, the loop
// keeps serving (frames, heartbeats, commands), and when the cause goes the fault clears by itself
// (FAULT with active = 0, console line, fault line low). Also the seeded injectors of
// `pickline --inject-faults` (fault_injection.hpp).
#include "firmware/app/fault_injection.hpp"

#include <fcntl.h>
#include <pty.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <initializer_list>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "drivers/link/serial_port.hpp"
#include "drivers/replay/replay_source.hpp"
#include "firmware/app/frame_loop.hpp"
#include "firmware/app/profiles/inspect_profile.hpp"
#include "firmware/protocol/message_text.hpp"
#include "tests/drivers/replay/replay_fixture.hpp"
#include "tests/firmware/app/configure_loop.hpp"
#include "tests/firmware/app/fake_controller_link.hpp"
#include "tests/support/alloc_guard.hpp"

namespace pickline {
namespace {

// What the scripted camera does on its next grabs; once the script is empty it passes frames on.
enum class Act { kFrame, kStall, kShort, kCorrupt, kGone };

class ScriptedCamera final : public CameraSource {
public:
    explicit ScriptedCamera(CameraSource& inner) : inner_(inner) {}
    const char* description() const noexcept override { return "scripted camera"; }
    Expected<CameraFormat> configure(Arena& arena) noexcept override { return inner_.configure(arena); }
    GrabResult grab(RgbdFrame& frame, int timeout_ms) noexcept override {
        const Act act = head_ == tail_ ? Act::kFrame : acts_[head_++ % acts_.size()];
        switch (act) {
            case Act::kStall: return GrabResult::timeout();
            case Act::kGone:
                frame.status = FrameStatus::kError;
                return GrabResult::failed(Error::make(ErrorCode::kDevice, "v4l2: camera lost, reconnecting"));
            case Act::kShort:
            case Act::kCorrupt: {
                GrabResult r = inner_.grab(frame, timeout_ms);
                if (r.outcome() != GrabOutcome::kFrame) return r;
                frame.status = FrameStatus::kError;
                return GrabResult::failed(Error::make(
                    ErrorCode::kFormat, act == Act::kShort ? "v4l2 depth: short buffer, 1024 of 2048 bytes"
                                                           : "v4l2 depth: corrupt buffer (bad header)"));
            }
            case Act::kFrame: break;
        }
        return inner_.grab(frame, timeout_ms);
    }
    // Queues what the next grabs do (a fixed ring: scripting allocates nothing).
    void queue(std::initializer_list<Act> acts) noexcept {
        for (Act a : acts) acts_[tail_++ % acts_.size()] = a;
    }
    void repeat(Act act, int n) noexcept {
        for (int i = 0; i < n; ++i) acts_[tail_++ % acts_.size()] = act;
    }

private:
    CameraSource& inner_;
    std::array<Act, 64> acts_{};
    std::size_t head_ = 0;
    std::size_t tail_ = 0;
};

class FaultInjectionTest : public ::testing::Test {
protected:
    void SetUp() override {
        spec_.frames = 4;
        test::writeReplayFixture(dir_.path(), spec_);
        options_.link = &link_;
        options_.gpio = &gpio_;
        options_.dropWhenFull = false;
        options_.ringSlots = 4;
        options_.frameTimeout_ms = 50;
    }
    void TearDown() override {
        if (consoleFd_ >= 0) ::close(consoleFd_);
    }
    void start() {
        ReplayOptions ro;
        ro.maxPngBytes = 1u << 20;
        ro.loop = true;  // a camera that never ends
        auto s = ReplaySource::open(dir_.path(), ro);
        ASSERT_TRUE(s) << s.error().message();
        replay_ = std::move(*s);
        camera_ = std::make_unique<ScriptedCamera>(*replay_);
        consoleFd_ = ::open(dir_.file("console.txt").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        options_.consoleFd = consoleFd_;
        loop_ = std::make_unique<FrameLoop>();
        ASSERT_TRUE(test::configureLoop(*loop_, config_, options_, *camera_, {&inspect_}, arena_));
        loop_->serviceControl();  // lines set: ready high, fault low
    }
    // One capture and, when a frame was handed over, its processing; then the control half.
    CaptureStep step() {
        const CaptureStep s = loop_->captureStep(50);
        if (s == CaptureStep::kHandedOver) {
            EXPECT_TRUE(loop_->processStep());
        }
        loop_->serviceControl();
        return s;
    }
    // The loop still serves the controller: a PING is answered OK with its token.
    void expectServing(std::uint16_t token) {
        link_.command(PL_CMD_PING, 0, token);
        loop_->serviceControl();
        EXPECT_EQ(link_.lastAck().token, token);
        EXPECT_EQ(link_.lastAck().result, PL_ACK_OK);
    }
    // The fault was raised once and then cleared: FAULT active = 1 first, active = 0 last, the
    // console told both, the fault line is low and no fault is latched.
    void expectRaisedAndCleared(std::uint16_t code, std::uint8_t severity) {
        const auto faults = link_.faults(code);
        ASSERT_GE(faults.size(), 2u) << faultCodeName(code);
        EXPECT_EQ(faults.front().active, 1);
        EXPECT_EQ(faults.front().severity, severity);
        EXPECT_EQ(faults.back().active, 0);
        EXPECT_EQ(loop_->faultBits(), 0u);
        EXPECT_FALSE(gpio_.fault());
        EXPECT_EQ(loop_->heartbeat().state, PL_STATE_RUNNING);
        const std::string text = console();
        const std::string name = faultCodeName(code);
        EXPECT_NE(text.find("pickline: fault " + name + " ("), std::string::npos) << text;
        EXPECT_NE(text.find("pickline: fault " + name + " cleared"), std::string::npos) << text;
    }
    std::string console() { return test::readFile(dir_.file("console.txt")); }

    test::TempDir dir_;
    test::ReplayFixtureSpec spec_;
    Config config_;
    FrameLoopOptions options_;
    InspectProfile inspect_;
    test::FakeLink link_;
    FakeGpioLines gpio_;
    std::unique_ptr<ReplaySource> replay_;
    std::unique_ptr<ScriptedCamera> camera_;
    std::unique_ptr<FrameLoop> loop_;
    std::unique_ptr<Arena> arena_;
    int consoleFd_ = -1;
};

TEST_F(FaultInjectionTest, CameraStallIsATimeoutFaultThatClearsWithTheNextFrame) {
    start();
    ASSERT_EQ(step(), CaptureStep::kHandedOver);
    camera_->queue({Act::kStall});
    ASSERT_EQ(step(), CaptureStep::kTimeout);
    EXPECT_NE(loop_->faultBits() & PL_FAULT_BIT(PL_FAULT_CAMERA_TIMEOUT), 0u);
    EXPECT_TRUE(gpio_.fault());
    EXPECT_EQ(loop_->heartbeat().active_fault, PL_FAULT_CAMERA_TIMEOUT);
    EXPECT_EQ(loop_->heartbeat().state, PL_STATE_RUNNING);  // a warning: the harvest goes on
    expectServing(1);
    ASSERT_EQ(step(), CaptureStep::kHandedOver);
    expectRaisedAndCleared(PL_FAULT_CAMERA_TIMEOUT, 1);
    EXPECT_EQ(loop_->counts().processed, 2u);
    EXPECT_EQ(loop_->counts().errors, 0u);
    EXPECT_EQ(loop_->timeouts(), 1u);
}

TEST_F(FaultInjectionTest, StoppedCameraIsReportedOnceWhileTheLoopServesOn) {
    options_.heartbeat_ms = 1;
    start();
    camera_->repeat(Act::kStall, 20);
    for (int i = 0; i < 20; ++i) {
        ASSERT_EQ(step(), CaptureStep::kTimeout);
        if (i % 5 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    // One FAULT for the stall, not one per timeout; heartbeats go on and carry it.
    EXPECT_EQ(link_.faults(PL_FAULT_CAMERA_TIMEOUT).size(), 1u);
    const auto beats = link_.ofType(PL_MSG_HEARTBEAT);
    ASSERT_GE(beats.size(), 2u);
    EXPECT_EQ(beats.back().u.heartbeat.active_fault, PL_FAULT_CAMERA_TIMEOUT);
    EXPECT_NE(beats.back().u.heartbeat.fault_bits & PL_FAULT_BIT(PL_FAULT_CAMERA_TIMEOUT), 0u);
    expectServing(2);
    EXPECT_EQ(loop_->timeouts(), 20u);
    ASSERT_EQ(step(), CaptureStep::kHandedOver);  // the camera gives frames again
    expectRaisedAndCleared(PL_FAULT_CAMERA_TIMEOUT, 1);
}

TEST_F(FaultInjectionTest, ShortAndCorruptBuffersAreBadFramesAndTheNextFrameClearsThem) {
    start();
    camera_->queue({Act::kShort, Act::kCorrupt});
    ASSERT_EQ(step(), CaptureStep::kHandedOver);
    EXPECT_NE(loop_->faultBits() & PL_FAULT_BIT(PL_FAULT_BAD_FRAME), 0u);
    EXPECT_TRUE(gpio_.fault());
    expectServing(3);
    ASSERT_EQ(step(), CaptureStep::kHandedOver);
    EXPECT_TRUE(gpio_.fault());
    const auto frames = link_.ofType(PL_MSG_FRAME);
    ASSERT_EQ(frames.size(), 2u);
    EXPECT_EQ(frames[0].u.frame.status, PL_FRAME_ERROR);  // each bad frame is told, not hidden
    EXPECT_EQ(frames[1].u.frame.status, PL_FRAME_ERROR);
    const auto raised = link_.faults(PL_FAULT_BAD_FRAME);
    ASSERT_EQ(raised.size(), 2u);
    EXPECT_EQ(raised[1].count, 2u);
    EXPECT_NE(console().find("short buffer, 1024 of 2048 bytes"), std::string::npos) << console();
    ASSERT_EQ(step(), CaptureStep::kHandedOver);
    expectRaisedAndCleared(PL_FAULT_BAD_FRAME, 1);
    EXPECT_EQ(link_.ofType(PL_MSG_FRAME).back().u.frame.status, PL_FRAME_OK);
    EXPECT_EQ(loop_->counts().errors, 2u);
    EXPECT_EQ(loop_->counts().processed, 3u);
}

TEST_F(FaultInjectionTest, VanishedCameraIsAnErrorUntilItReturns) {
    start();
    camera_->queue({Act::kGone, Act::kGone, Act::kGone});
    for (int i = 0; i < 3; ++i) ASSERT_EQ(step(), CaptureStep::kHandedOver);
    EXPECT_EQ(loop_->heartbeat().state, PL_STATE_FAULT);
    EXPECT_EQ(loop_->heartbeat().active_fault, PL_FAULT_CAMERA_LOST);
    EXPECT_TRUE(gpio_.fault());
    expectServing(4);
    ASSERT_EQ(step(), CaptureStep::kHandedOver);
    expectRaisedAndCleared(PL_FAULT_CAMERA_LOST, 2);
    EXPECT_EQ(loop_->counts().errors, 3u);
}

TEST_F(FaultInjectionTest, CanWriteFailuresClearWhenTheBusTakesMessagesAgain) {
    link_.linkName = "can";
    start();
    link_.failSends = true;
    ASSERT_EQ(step(), CaptureStep::kHandedOver);
    EXPECT_NE(loop_->faultBits() & PL_FAULT_BIT(PL_FAULT_LINK_WRITE), 0u);
    EXPECT_TRUE(gpio_.fault());
    EXPECT_EQ(loop_->heartbeat().state, PL_STATE_FAULT);
    ASSERT_EQ(step(), CaptureStep::kHandedOver);  // frames go on while the link is down
    link_.failSends = false;
    std::this_thread::sleep_for(std::chrono::milliseconds(110));  // the link's retry wait
    ASSERT_EQ(step(), CaptureStep::kHandedOver);
    const auto cleared = link_.faults(PL_FAULT_LINK_WRITE);
    ASSERT_EQ(cleared.size(), 1u);  // the raise could not be sent; its clear tells what was lost
    EXPECT_EQ(cleared[0].active, 0);
    EXPECT_GE(cleared[0].detail, 2u);
    EXPECT_EQ(loop_->faultBits(), 0u);
    EXPECT_FALSE(gpio_.fault());
    EXPECT_NE(console().find("pickline: fault link_write (error)"), std::string::npos) << console();
    EXPECT_NE(console().find("pickline: link can is back"), std::string::npos) << console();
    EXPECT_EQ(loop_->counts().processed, 3u);
}

TEST_F(FaultInjectionTest, BusOffIsItsOwnFaultAndRecovers) {
    link_.linkName = "can";
    start();
    link_.failSends = true;
    link_.busOff = true;
    ASSERT_EQ(step(), CaptureStep::kHandedOver);
    EXPECT_NE(loop_->faultBits() & PL_FAULT_BIT(PL_FAULT_LINK_BUS_OFF), 0u);
    EXPECT_EQ(loop_->heartbeat().active_fault, PL_FAULT_LINK_BUS_OFF);
    EXPECT_TRUE(gpio_.fault());
    link_.failSends = false;
    link_.busOff = false;
    std::this_thread::sleep_for(std::chrono::milliseconds(110));
    ASSERT_EQ(step(), CaptureStep::kHandedOver);
    const auto cleared = link_.faults(PL_FAULT_LINK_BUS_OFF);
    ASSERT_EQ(cleared.size(), 1u);
    EXPECT_EQ(cleared[0].active, 0);
    EXPECT_EQ(cleared[0].severity, 2);
    EXPECT_EQ(loop_->faultBits(), 0u);
    EXPECT_FALSE(gpio_.fault());
    EXPECT_NE(console().find("pickline: fault link_bus_off (error): fake link: write failed (bus-off)"),
              std::string::npos)
        << console();
}

TEST_F(FaultInjectionTest, PeerThatHungUpIsReopenedAndTheFaultClears) {
    start();
    link_.peerGone = true;
    ASSERT_EQ(step(), CaptureStep::kHandedOver);  // the poll finds the peer gone
    EXPECT_NE(loop_->faultBits() & PL_FAULT_BIT(PL_FAULT_LINK_PEER_LOST), 0u);
    EXPECT_TRUE(gpio_.fault());
    EXPECT_NE(console().find("pickline: fault link_peer_lost (error): fake link: the peer hung up"),
              std::string::npos)
        << console();
    std::this_thread::sleep_for(std::chrono::milliseconds(110));
    ASSERT_EQ(step(), CaptureStep::kHandedOver);  // still gone: reopening fails, frames go on
    EXPECT_GE(link_.reconnects, 1);
    EXPECT_TRUE(gpio_.fault());
    link_.peerGone = false;
    std::this_thread::sleep_for(std::chrono::milliseconds(110));
    loop_->serviceControl();  // reopened and polled: back
    const auto faults = link_.faults(PL_FAULT_LINK_PEER_LOST);
    ASSERT_FALSE(faults.empty());
    EXPECT_EQ(faults.back().active, 0);
    EXPECT_EQ(loop_->faultBits(), 0u);
    EXPECT_FALSE(gpio_.fault());
    expectServing(5);
    EXPECT_EQ(loop_->counts().processed, 2u);
}

TEST_F(FaultInjectionTest, BadCommandClearsWithTheNextValidCommand) {
    start();
    link_.garbage = 2;
    loop_->serviceControl();
    EXPECT_TRUE(gpio_.fault());
    expectServing(6);
    const auto faults = link_.faults(PL_FAULT_BAD_COMMAND);
    ASSERT_EQ(faults.size(), 2u);
    EXPECT_EQ(faults[0].active, 1);
    EXPECT_EQ(faults[1].active, 0);
    EXPECT_FALSE(gpio_.fault());
}

TEST_F(FaultInjectionTest, FaultsAndRecoveriesAllocateNothing) {
    options_.heartbeat_ms = 1;
    start();
    ASSERT_EQ(step(), CaptureStep::kHandedOver);
    test::AllocationGuard guard;
    for (int i = 0; i < 20; ++i) {
        camera_->queue({Act::kStall, Act::kShort, Act::kGone, Act::kFrame});
        link_.garbage = 1;
        for (int k = 0; k < 4; ++k) step();
        link_.command(PL_CMD_PING, 0, 1);  // a valid command after the garbage clears BAD_COMMAND
        loop_->serviceControl();
        link_.sent.clear();
    }
    EXPECT_EQ(guard.total(), 0u);
    EXPECT_EQ(loop_->faultBits(), 0u);
    EXPECT_FALSE(gpio_.fault());
}

// A real serial line: the controller's end of a pseudo-terminal closes (the peer hangs up) and a
// new one appears under the same device name (a symlink, as udev gives a re-plugged adapter).
TEST(SerialPeerFault, ControllerThatHangsUpAndReturnsIsServedAgain) {
    test::TempDir dir;
    const std::string device = dir.file("ttyController");
    struct Pty {
        int master = -1;
        int slave = -1;
        std::string name;
        Pty() {
            char n[256];
            EXPECT_EQ(::openpty(&master, &slave, n, nullptr, nullptr), 0);
            name = n;
        }
        void close() {
            if (master >= 0) ::close(master);
            if (slave >= 0) ::close(slave);
            master = slave = -1;
        }
    };
    Pty first;
    std::filesystem::create_symlink(first.name, device);
    LinkOptions o;
    o.backend = LinkBackend::kSerial;
    o.serialDevice = device;
    auto link = openControllerLink(o);
    ASSERT_TRUE(link) << link.error().message();

    test::ReplayFixtureSpec spec;
    spec.frames = 3;
    test::writeReplayFixture(dir.path(), spec);
    ReplayOptions ro;
    ro.maxPngBytes = 1u << 20;
    ro.loop = true;
    auto replay = ReplaySource::open(dir.path(), ro);
    ASSERT_TRUE(replay);
    FakeGpioLines gpio;
    FrameLoopOptions options;
    options.link = link->get();
    options.gpio = &gpio;
    options.dropWhenFull = false;
    Config config;
    InspectProfile inspect;
    FrameLoop loop;
    Arena sizing = Arena::sizing();
    ASSERT_TRUE(loop.configure(config, options, **replay, inspect, sizing));
    auto arena = Arena::create(sizing.used());
    ASSERT_TRUE(arena);
    ASSERT_TRUE(loop.configure(config, options, **replay, inspect, *arena));
    const auto frameAndControl = [&] {
        ASSERT_EQ(loop.captureStep(100), CaptureStep::kHandedOver);
        ASSERT_TRUE(loop.processStep());
        loop.serviceControl();
    };
    frameAndControl();
    EXPECT_FALSE(gpio.fault());

    first.close();  // the controller hangs up
    std::filesystem::remove(device);
    frameAndControl();
    frameAndControl();
    EXPECT_NE(loop.faultBits() & (PL_FAULT_BIT(PL_FAULT_LINK_PEER_LOST) | PL_FAULT_BIT(PL_FAULT_LINK_WRITE)), 0u);
    EXPECT_TRUE(gpio.fault());
    EXPECT_EQ(loop.heartbeat().state, PL_STATE_FAULT);
    EXPECT_EQ(loop.counts().processed, 3u);  // the frames go on without it

    Pty second;  // plugged in again
    std::filesystem::create_symlink(second.name, device);
    auto port = SerialPort::adopt(second.master, 115200, "controller");
    ASSERT_TRUE(port);
    pl_message ping{};
    ping.type = PL_MSG_COMMAND;
    ping.u.command = {PL_CMD_PING, 0, 0x4242, 0};
    std::array<std::uint8_t, PL_SERIAL_MAX_FRAME> frame{};
    const int n = pl_serial_encode(&ping, 1, frame.data(), frame.size());
    ASSERT_GT(n, 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(110));  // the retry wait
    loop.serviceControl();  // reopened
    ASSERT_TRUE(port->writeAll({frame.data(), static_cast<std::size_t>(n)}, 1000));
    pl_serial_decoder d;
    pl_serial_decoder_init(&d);
    bool acked = false;
    bool cleared = false;
    std::array<std::uint8_t, 512> buf{};
    for (int tries = 0; tries < 40 && !(acked && cleared); ++tries) {
        loop.serviceControl();
        if (tries % 4 == 0) frameAndControl();
        auto got = port->read(buf, 20);
        ASSERT_TRUE(got) << got.error().message();
        for (std::size_t i = 0; i < *got; ++i) {
            pl_message m{};
            std::uint8_t seq = 0;
            if (pl_serial_decoder_push(&d, buf[i], &m, &seq) != 1) continue;
            acked = acked || (m.type == PL_MSG_ACK && m.u.ack.token == 0x4242 && m.u.ack.result == PL_ACK_OK);
            cleared = cleared || (m.type == PL_MSG_FAULT && m.u.fault.active == 0 &&
                                  (m.u.fault.code == PL_FAULT_LINK_PEER_LOST || m.u.fault.code == PL_FAULT_LINK_WRITE));
        }
    }
    EXPECT_TRUE(acked);
    EXPECT_TRUE(cleared);
    EXPECT_EQ(loop.faultBits(), 0u);
    EXPECT_FALSE(gpio.fault());
    second.close();
}

// The seeded injectors: every kind of camera fault comes, the counts add up, the same seed gives
// the same faults, and a rate of 0 passes everything through.
TEST(FaultInjectors, CameraFaultsAreSeededCountedAndOfEveryKind) {
    test::TempDir dir;
    test::ReplayFixtureSpec spec;
    spec.frames = 3;
    test::writeReplayFixture(dir.path(), spec);
    const auto run = [&](double rate, std::uint64_t seed, std::vector<int>& outcomes) {
        ReplayOptions ro;
        ro.maxPngBytes = 1u << 20;
        ro.loop = true;
        auto replay = ReplaySource::open(dir.path(), ro);
        EXPECT_TRUE(replay);
        FaultInjectionOptions o;
        o.seed = seed;
        o.rate = rate;
        o.stall_ms = 0;
        FaultyCamera camera(**replay, o);
        Arena sizing = Arena::sizing();
        EXPECT_TRUE(camera.configure(sizing));
        auto arena = Arena::create(sizing.used());
        auto format = camera.configure(*arena);
        EXPECT_TRUE(format);
        std::vector<Rgb8> colour(static_cast<std::size_t>(format->colourWidth * format->colourHeight));
        std::vector<std::uint16_t> depth(static_cast<std::size_t>(format->depthWidth * format->depthHeight));
        RgbdFrame frame;
        frame.colour = ColourView::packed(colour.data(), format->colourWidth, format->colourHeight);
        frame.depth = DepthView::packed(depth.data(), format->depthWidth, format->depthHeight);
        int errors = 0;
        int timeouts = 0;
        for (int i = 0; i < 400; ++i) {
            const GrabResult r = camera.grab(frame, 10);
            outcomes.push_back(static_cast<int>(r.outcome()));
            errors += r.outcome() == GrabOutcome::kError;
            timeouts += r.outcome() == GrabOutcome::kTimeout;
        }
        const InjectedCameraFaults& f = camera.injected();
        EXPECT_EQ(f.failedFrames(), static_cast<std::uint64_t>(errors));
        EXPECT_EQ(f.stalls, static_cast<std::uint64_t>(timeouts));
        return f;
    };
    std::vector<int> a;
    std::vector<int> b;
    std::vector<int> clean;
    const InjectedCameraFaults f = run(0.2, 42, a);
    EXPECT_GT(f.stalls, 0u);
    EXPECT_GT(f.corrupt, 0u);
    EXPECT_GT(f.shortFrames, 0u);
    EXPECT_GT(f.vanishings, 0u);
    EXPECT_GE(f.lostGrabs, f.vanishings);
    run(0.2, 42, b);
    EXPECT_EQ(a, b);
    const InjectedCameraFaults none = run(0.0, 42, clean);
    EXPECT_EQ(none.failedFrames() + none.stalls, 0u);
    for (int outcome : clean) EXPECT_EQ(outcome, static_cast<int>(GrabOutcome::kFrame));
}

TEST(FaultInjectors, LinkRefusesSendsInBurstsAndCountsThem) {
    test::FakeLink inner;
    FaultInjectionOptions o;
    o.seed = 3;
    o.rate = 0.4;  // a tenth of the sends start an outage
    FaultyLink link(inner, o);
    pl_message m{};
    m.type = PL_MSG_HEARTBEAT;
    int failed = 0;
    for (int i = 0; i < 1000; ++i) failed += link.send(m) ? 0 : 1;
    EXPECT_GT(link.injectedOutages(), 10u);
    EXPECT_EQ(link.injectedFailures(), static_cast<std::uint64_t>(failed));
    EXPECT_EQ(link.stats().sendFailures, static_cast<std::uint64_t>(failed));
    EXPECT_EQ(inner.stats().messagesSent + static_cast<std::uint64_t>(failed), 1000u);
    EXPECT_STREQ(link.name(), "fake");
}

}  // namespace
}  // namespace pickline
