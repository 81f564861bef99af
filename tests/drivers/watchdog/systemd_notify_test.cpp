#include "drivers/watchdog/systemd_notify.hpp"

#include <unistd.h>

#include <cstdlib>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/notify_socket.hpp"

namespace pickline {
namespace {

TEST(SystemdNotifier, OutsideSystemdEverythingIsANoOp) {
    ::unsetenv("NOTIFY_SOCKET");
    SystemdNotifier n;
    ASSERT_TRUE(n.open());
    EXPECT_FALSE(n.active());
    EXPECT_TRUE(n.ready());
    EXPECT_TRUE(n.feedWatchdog());
}

TEST(SystemdNotifier, SendsTheProtocolDatagrams) {
    test::NotifySocket manager(testing::TempDir() + "/pickline-notify-" + std::to_string(::getpid()), "5000000");
    ASSERT_TRUE(manager.ok());
    SystemdNotifier n;
    ASSERT_TRUE(n.open());
    EXPECT_TRUE(n.active());
    EXPECT_EQ(n.watchdogInterval_us(), 2500000);
    ASSERT_TRUE(n.ready());
    ASSERT_TRUE(n.feedWatchdog());
    ASSERT_TRUE(n.status("3 lines in frame 17"));
    const std::vector<std::string> got = manager.received();
    ASSERT_EQ(got.size(), 3u);
    EXPECT_EQ(got[0], "READY=1");
    EXPECT_EQ(got[1], "WATCHDOG=1");
    EXPECT_EQ(got[2], "STATUS=3 lines in frame 17");
}

TEST(SystemdNotifier, FeedsTheWatchdogAtHalfItsPeriod) {
    test::NotifySocket manager(testing::TempDir() + "/pickline-feed-" + std::to_string(::getpid()), "5000000");
    ASSERT_TRUE(manager.ok());
    SystemdNotifier n;
    ASSERT_TRUE(n.open());
    const std::int64_t t0 = 1'000'000'000;
    EXPECT_TRUE(n.feedIfDue(t0));                    // the first call feeds
    EXPECT_FALSE(n.feedIfDue(t0 + 2'499'999'999));   // within 2.5 s: not again
    EXPECT_TRUE(n.feedIfDue(t0 + 2'500'000'000));
    EXPECT_FALSE(n.feedIfDue(t0 + 2'600'000'000));
    EXPECT_EQ(manager.received(), (std::vector<std::string>{"WATCHDOG=1", "WATCHDOG=1"}));
    ::setenv("WATCHDOG_USEC", "0", 1);  // no watchdog: never fed
    SystemdNotifier off;
    ASSERT_TRUE(off.open());
    EXPECT_FALSE(off.feedIfDue(t0));
}

TEST(SystemdNotifier, BadSocketNameIsAnError) {
    ::setenv("NOTIFY_SOCKET", "relative/path", 1);
    SystemdNotifier n;
    EXPECT_FALSE(n.open());
    ::unsetenv("NOTIFY_SOCKET");
}

}  // namespace
}  // namespace pickline
