#include "drivers/link/can_socket.hpp"

#include <gtest/gtest.h>

namespace pickline {
namespace {

// SocketCAN needs a kernel with CAN (a board, or vcan). Where there is none the socket tests skip;
// the frames themselves are proven through the candump log path.
TEST(CanSocket, OpenReportsAMissingInterfaceOrProtocolClearly) {
    auto s = CanSocket::open("pickline-nocan0", false);
    ASSERT_FALSE(s);
    if (!CanSocket::protocolAvailable()) {
        EXPECT_NE(std::string(s.error().message()).find("no SocketCAN"), std::string::npos);
    } else {
        EXPECT_EQ(s.error().code(), ErrorCode::kNotFound);
    }
}

TEST(CanSocket, LoopbackOnVcan0) {
    if (!CanSocket::protocolAvailable()) GTEST_SKIP() << "this kernel has no SocketCAN";
    auto tx = CanSocket::open("vcan0", true);
    auto rx = CanSocket::open("vcan0", true);
    if (!tx || !rx) GTEST_SKIP() << "no vcan0 interface";
    CanFrame f;
    f.id = 0x325;
    f.fd = true;
    f.length = 48;
    for (std::uint8_t i = 0; i < 48; ++i) f.data[i] = i;
    auto sent = tx->send(f, 100);
    ASSERT_TRUE(sent);
    CanFrame got;
    auto r = rx->receive(got, 500);
    ASSERT_TRUE(r);
    ASSERT_EQ(*r, CanIo::kDone);
    EXPECT_EQ(got.id, f.id);
    EXPECT_EQ(got.length, 48);
    EXPECT_EQ(got.data[47], 47);
}

}  // namespace
}  // namespace pickline
