#include "drivers/watchdog/systemd_notify.hpp"

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <string>

#include <gtest/gtest.h>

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
    const std::string path = testing::TempDir() + "/pickline-notify-" + std::to_string(::getpid());
    ::unlink(path.c_str());
    const int s = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    ASSERT_GE(s, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    std::strncpy(addr.sun_path, path.c_str(), sizeof addr.sun_path - 1);
    ASSERT_EQ(::bind(s, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
    ::setenv("NOTIFY_SOCKET", path.c_str(), 1);
    ::setenv("WATCHDOG_USEC", "5000000", 1);
    SystemdNotifier n;
    ASSERT_TRUE(n.open());
    EXPECT_TRUE(n.active());
    EXPECT_EQ(n.watchdogInterval_us(), 2500000);
    ASSERT_TRUE(n.ready());
    ASSERT_TRUE(n.feedWatchdog());
    ASSERT_TRUE(n.status("3 lines in frame 17"));
    char buf[512];
    std::string got[3];
    for (auto& g : got) {
        const ssize_t len = ::recv(s, buf, sizeof buf, 0);
        ASSERT_GT(len, 0);
        g.assign(buf, static_cast<std::size_t>(len));
    }
    EXPECT_EQ(got[0], "READY=1");
    EXPECT_EQ(got[1], "WATCHDOG=1");
    EXPECT_EQ(got[2], "STATUS=3 lines in frame 17");
    ::close(s);
    ::unlink(path.c_str());
    ::unsetenv("NOTIFY_SOCKET");
    ::unsetenv("WATCHDOG_USEC");
}

TEST(SystemdNotifier, FeedsTheWatchdogAtHalfItsPeriod) {
    const std::string path = testing::TempDir() + "/pickline-feed-" + std::to_string(::getpid());
    ::unlink(path.c_str());
    const int s = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
    ASSERT_GE(s, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    std::strncpy(addr.sun_path, path.c_str(), sizeof addr.sun_path - 1);
    ASSERT_EQ(::bind(s, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
    ::setenv("NOTIFY_SOCKET", path.c_str(), 1);
    ::setenv("WATCHDOG_USEC", "5000000", 1);
    SystemdNotifier n;
    ASSERT_TRUE(n.open());
    const std::int64_t t0 = 1'000'000'000;
    EXPECT_TRUE(n.feedIfDue(t0));                    // the first call feeds
    EXPECT_FALSE(n.feedIfDue(t0 + 2'499'999'999));   // within 2.5 s: not again
    EXPECT_TRUE(n.feedIfDue(t0 + 2'500'000'000));
    EXPECT_FALSE(n.feedIfDue(t0 + 2'600'000'000));
    char buf[64];
    int datagrams = 0;
    for (ssize_t len; (len = ::recv(s, buf, sizeof buf, 0)) > 0; ++datagrams) {
        EXPECT_EQ(std::string(buf, static_cast<std::size_t>(len)), "WATCHDOG=1");
    }
    EXPECT_EQ(datagrams, 2);
    ::setenv("WATCHDOG_USEC", "0", 1);  // no watchdog: never fed
    SystemdNotifier off;
    ASSERT_TRUE(off.open());
    EXPECT_FALSE(off.feedIfDue(t0));
    ::close(s);
    ::unlink(path.c_str());
    ::unsetenv("NOTIFY_SOCKET");
    ::unsetenv("WATCHDOG_USEC");
}

TEST(SystemdNotifier, BadSocketNameIsAnError) {
    ::setenv("NOTIFY_SOCKET", "relative/path", 1);
    SystemdNotifier n;
    EXPECT_FALSE(n.open());
    ::unsetenv("NOTIFY_SOCKET");
}

}  // namespace
}  // namespace pickline
