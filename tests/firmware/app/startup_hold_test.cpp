// --wait-for-fix (startup_hold.hpp): a start-up that fails on the configuration or a model is told
// to the controller and on the console, the fault line is high, heartbeats say `fault`, PING is
// answered and everything else refused, and when a later attempt succeeds the fault clears itself.
#include "firmware/app/startup_hold.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/drivers/replay/replay_fixture.hpp"
#include "tests/firmware/app/fake_controller_link.hpp"
#include "tests/support/notify_socket.hpp"

namespace pickline {
namespace {

struct Attempts {
    int failuresLeft = 0;
    int calls = 0;
    test::FakeLink* link = nullptr;
};

Status attempt(void* context) {
    auto* a = static_cast<Attempts*>(context);
    ++a->calls;
    if (a->calls == 1 && a->link != nullptr) {
        a->link->command(PL_CMD_PING, 0, 31);     // the controller asks while start-up fails
        a->link->command(PL_CMD_TRIGGER, 0, 32);
    }
    if (a->failuresLeft-- > 0) {
        return PICKLINE_FAIL(ErrorCode::kParse, a->failuresLeft > 0 ? "pickline.toml:3: still broken"
                                                                    : "pickline.toml:3: broken another way");
    }
    return {};
}

class StartupHoldTest : public ::testing::Test {
protected:
    void SetUp() override {
        consoleFd_ = ::open(dir_.file("console.txt").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        options_.link = &link_;
        options_.gpio = &gpio_;
        options_.consoleFd = consoleFd_;
        options_.heartbeat_ms = 2;
        options_.retry_ms = 10;
        options_.poll_ms = 1;
    }
    void TearDown() override { ::close(consoleFd_); }
    std::string console() { return test::readFile(dir_.file("console.txt")); }

    test::TempDir dir_;
    test::FakeLink link_;
    FakeGpioLines gpio_;
    StartupHoldOptions options_;
    int consoleFd_ = -1;
};

// Under systemd the hold is a running service serving its fault: READY=1, the reason as STATUS=,
// and WATCHDOG=1 while it waits, so that WatchdogSec does not kill a pickline waiting for a fix.
TEST_F(StartupHoldTest, UnderSystemdTheHoldSaysReadyWithTheReasonAndFeedsTheWatchdog) {
    test::NotifySocket manager(dir_.file("notify.sock"), "4000");  // fed every 2 ms; the hold lasts 3 retries of 10 ms
    ASSERT_TRUE(manager.ok());
    SystemdNotifier notifier;
    const bool opened = static_cast<bool>(notifier.open());
    test::NotifySocket::unsetEnvironment();
    ASSERT_TRUE(opened);
    options_.notifier = &notifier;
    StartupHold hold(options_);
    Attempts a;
    a.failuresLeft = 2;
    std::atomic<bool> stop{false};
    const Error why = Error::make(ErrorCode::kParse, "citrus.gmm:2: not a GMM model");
    ASSERT_TRUE(hold.hold(PL_FAULT_MODEL, why, &attempt, &a, stop));
    const std::vector<std::string> got = manager.received();
    ASSERT_GE(got.size(), 3u);
    EXPECT_EQ(got[0], "READY=1");
    EXPECT_EQ(got[1], "STATUS=waiting for a fix: model: citrus.gmm:2: not a GMM model");
    for (std::size_t i = 2; i < got.size(); ++i) EXPECT_EQ(got[i], "WATCHDOG=1");
    EXPECT_GE(got.size() - 2, 5u) << "fed " << got.size() - 2 << " times in about 30 ms";
}

TEST_F(StartupHoldTest, ConfigFaultIsReportedServedAndClearedWhenStartUpWorks) {
    StartupHold hold(options_);
    Attempts a;
    a.failuresLeft = 2;
    a.link = &link_;
    std::atomic<bool> stop{false};
    const Error why = Error::make(ErrorCode::kOutOfRange, "pickline.toml:4: camera.frame_timeout_ms = 0 ms is out of range");
    ASSERT_TRUE(hold.hold(PL_FAULT_CONFIG, why, &attempt, &a, stop));
    EXPECT_EQ(a.calls, 3);
    EXPECT_EQ(hold.counts().attempts, 3u);
    const auto faults = link_.faults(PL_FAULT_CONFIG);
    ASSERT_EQ(faults.size(), 2u);
    EXPECT_EQ(faults[0].active, 1);
    EXPECT_EQ(faults[0].severity, 2);
    EXPECT_EQ(faults[1].active, 0);
    EXPECT_EQ(faults[1].detail, 3u);
    const auto beats = link_.ofType(PL_MSG_HEARTBEAT);
    ASSERT_FALSE(beats.empty());
    EXPECT_EQ(beats.back().u.heartbeat.state, PL_STATE_FAULT);
    EXPECT_EQ(beats.back().u.heartbeat.active_fault, PL_FAULT_CONFIG);
    EXPECT_EQ(beats.back().u.heartbeat.fault_bits, PL_FAULT_BIT(PL_FAULT_CONFIG));
    const auto acks = link_.ofType(PL_MSG_ACK);
    ASSERT_EQ(acks.size(), 2u);
    EXPECT_EQ(acks[0].u.ack.token, 31);
    EXPECT_EQ(acks[0].u.ack.result, PL_ACK_OK);
    EXPECT_EQ(acks[1].u.ack.token, 32);
    EXPECT_EQ(acks[1].u.ack.result, PL_ACK_REFUSED);
    EXPECT_FALSE(gpio_.fault());
    EXPECT_EQ(gpio_.faultChanges(), 2);  // high while held, low once cleared
    const std::string text = console();
    EXPECT_NE(text.find("pickline: fault config (error): pickline.toml:4: camera.frame_timeout_ms"), std::string::npos)
        << text;
    EXPECT_NE(text.find("still broken"), std::string::npos) << text;       // a new reason is told once
    EXPECT_NE(text.find("broken another way"), std::string::npos) << text;
    EXPECT_NE(text.find("pickline: fault config cleared: start-up succeeded on attempt 4"), std::string::npos)
        << text;
}

TEST_F(StartupHoldTest, StopEndsTheHoldWithTheLastReason) {
    StartupHold hold(options_);
    Attempts a;
    a.failuresLeft = 1000000;
    std::atomic<bool> stop{true};
    auto held = hold.hold(PL_FAULT_MODEL, Error::make(ErrorCode::kParse, "gmm.path x.gmm: line 1"), &attempt, &a, stop);
    ASSERT_FALSE(held);
    EXPECT_STREQ(held.error().message(), "gmm.path x.gmm: line 1");
    EXPECT_TRUE(gpio_.fault());  // still failing: the line stays high
    ASSERT_EQ(link_.faults(PL_FAULT_MODEL).size(), 1u);
    EXPECT_EQ(link_.faults(PL_FAULT_MODEL)[0].active, 1);
}

TEST_F(StartupHoldTest, WithoutALinkTheConsoleAndTheFaultLineStillTell) {
    options_.link = nullptr;
    StartupHold hold(options_);
    Attempts a;
    a.failuresLeft = 1;
    std::atomic<bool> stop{false};
    ASSERT_TRUE(hold.hold(PL_FAULT_MODEL, Error::make(ErrorCode::kNotFound, "svm_path: missing"), &attempt, &a, stop));
    EXPECT_FALSE(gpio_.fault());
    EXPECT_NE(console().find("pickline: fault model cleared"), std::string::npos) << console();
}

}  // namespace
}  // namespace pickline
