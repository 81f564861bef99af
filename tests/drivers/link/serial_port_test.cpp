#include "drivers/link/serial_port.hpp"

#include <fcntl.h>
#include <pty.h>
#include <unistd.h>

#include <array>
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

namespace pickline {
namespace {

struct PtyPair {
    int master = -1;
    int slave = -1;
    PtyPair() { EXPECT_EQ(::openpty(&master, &slave, nullptr, nullptr, nullptr), 0); }
    ~PtyPair() {
        if (master >= 0) ::close(master);
        if (slave >= 0) ::close(slave);
    }
};

TEST(SerialPort, BytesCrossAPseudoTerminal) {
    PtyPair pty;
    auto a = SerialPort::adopt(::dup(pty.master), 115200, "master");
    auto b = SerialPort::adopt(::dup(pty.slave), 115200, "slave");
    ASSERT_TRUE(a) << a.error().message();
    ASSERT_TRUE(b) << b.error().message();
    std::vector<std::uint8_t> sent(3000);
    for (std::size_t i = 0; i < sent.size(); ++i) sent[i] = static_cast<std::uint8_t>(i * 31);
    ASSERT_TRUE(a->writeAll(sent, 1000));
    std::vector<std::uint8_t> got;
    std::array<std::uint8_t, 256> buf{};
    while (got.size() < sent.size()) {
        auto n = b->read(buf, 1000);
        ASSERT_TRUE(n) << n.error().message();
        ASSERT_GT(*n, 0u) << "timed out after " << got.size() << " bytes";
        got.insert(got.end(), buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(*n));
    }
    EXPECT_EQ(got, sent);
}

TEST(SerialPort, ReadTimesOutWithZeroBytes) {
    PtyPair pty;
    auto b = SerialPort::adopt(::dup(pty.slave), 9600, "slave");
    ASSERT_TRUE(b);
    std::array<std::uint8_t, 16> buf{};
    auto n = b->read(buf, 20);
    ASSERT_TRUE(n);
    EXPECT_EQ(*n, 0u);
}

TEST(SerialPort, VanishedPeerIsADeviceError) {
    PtyPair pty;
    auto a = SerialPort::adopt(::dup(pty.master), 115200, "master");
    ASSERT_TRUE(a);
    ::close(pty.slave);
    pty.slave = -1;
    std::array<std::uint8_t, 16> buf{};
    auto n = a->read(buf, 100);
    ASSERT_FALSE(n);
    EXPECT_EQ(n.error().code(), ErrorCode::kDevice);
}

TEST(SerialPort, BadBaudAndMissingDeviceAreClearErrors) {
    PtyPair pty;
    auto bad = SerialPort::adopt(::dup(pty.slave), 12345, "slave");
    ASSERT_FALSE(bad);
    EXPECT_NE(std::string(bad.error().message()).find("12345"), std::string::npos);
    auto missing = SerialPort::open("/dev/pickline-no-such-tty", 115200);
    ASSERT_FALSE(missing);
    EXPECT_EQ(missing.error().code(), ErrorCode::kNotFound);
    int fds[2];
    ASSERT_EQ(::pipe(fds), 0);
    ::close(fds[1]);
    auto notTty = SerialPort::adopt(fds[0], 115200, "pipe");
    ASSERT_FALSE(notTty);
    EXPECT_NE(std::string(notTty.error().message()).find("not a serial line"), std::string::npos);
}

}  // namespace
}  // namespace pickline
