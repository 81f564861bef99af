#include "drivers/link/candump_log.hpp"

#include <cstdio>
#include <cstring>
#include <string_view>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "tests/support/alloc_guard.hpp"

namespace pickline {
namespace {

TEST(Candump, FormatsClassicAndFdLines) {
    CanFrame c;
    c.id = 0x305;
    c.length = 8;
    for (std::uint8_t i = 0; i < 8; ++i) c.data[i] = static_cast<std::uint8_t>(0xA0 + i);
    char line[192];
    ASSERT_GT(formatCandumpLine(c, 1700000000123456LL, "can0", line, sizeof line), 0u);
    EXPECT_STREQ(line, "(1700000000.123456) can0 305#A0A1A2A3A4A5A6A7\n");
    CanFrame fd;
    fd.id = 0x325;
    fd.fd = true;
    fd.length = 12;
    fd.data[0] = 0x01;
    ASSERT_GT(formatCandumpLine(fd, 5, "can1", line, sizeof line), 0u);
    EXPECT_STREQ(line, "(0.000005) can1 325##1010000000000000000000000\n");
    char small[20];
    EXPECT_EQ(formatCandumpLine(fd, 5, "can1", small, sizeof small), 0u);
}

TEST(Candump, ParseRoundTrip) {
    for (bool fd : {false, true}) {
        CanFrame f;
        f.id = 0x7FF;
        f.fd = fd;
        f.length = fd ? 64 : 3;
        for (std::size_t i = 0; i < sizeof f.data; ++i) f.data[i] = static_cast<std::uint8_t>(i * 7);
        char line[192];
        ASSERT_GT(formatCandumpLine(f, 42000001, "can0", line, sizeof line), 0u);
        auto rec = parseCandumpLine(line);
        ASSERT_TRUE(rec) << rec.error().message();
        EXPECT_EQ(rec->t_us, 42000001);
        EXPECT_STREQ(rec->interface, "can0");
        EXPECT_EQ(rec->frame.id, f.id);
        EXPECT_EQ(rec->frame.fd, fd);
        ASSERT_EQ(rec->frame.length, f.length);
        for (std::uint8_t i = 0; i < f.length; ++i) EXPECT_EQ(rec->frame.data[i], f.data[i]);
    }
}

TEST(Candump, MalformedLinesSayWhatIsWrong) {
    const char* bad[] = {
        "",
        "1700000000.123456 can0 305#00",
        "(1700000000.12) can0 305#00",
        "(1700000000.123456)can0 305#00",
        "(1700000000.123456) can0 30#00",
        "(1700000000.123456) can0 805#00",
        "(1700000000.123456) can0 305#0",
        "(1700000000.123456) can0 305#0011223344556677889",
        "(1700000000.123456) can0 305#001122334455667788",
        "(1700000000.123456) can0 325##100112233445566778899",
        "(1700000000.123456) can0 305#R",
        "(1700000000.123456) can0 3G5#00",
        "(1700000000.123456) can0 305#zz",
        "(1700000000.123456) averyveryverylongname 305#00",
        "(9999999999999.000000) can0 305#00",  // t_us would overflow (found by tests/fuzz/candump_line)
    };
    for (const char* line : bad) {
        auto r = parseCandumpLine(line);
        EXPECT_FALSE(r) << "accepted: " << line;
        if (!r) {
            EXPECT_GT(std::strlen(r.error().message()), 10u);
        }
    }
}

// A NUL or control byte in the interface name (found by tests/fuzz/candump_line) was taken into
// the name, which then printed cut short and did not parse back.
TEST(Candump, InterfaceNamesWithControlBytesAreRefused) {
    using namespace std::string_view_literals;
    for (const std::string_view line : {"(1700000000.123456) \0can0 305#00"sv, "(1700000000.123456) ca\x01n0 305#00"sv,
                                        "(1700000000.123456) can\x7f 305#00"sv}) {
        auto r = parseCandumpLine(line);
        EXPECT_FALSE(r) << "accepted a control byte in the interface name";
        if (!r) {
            EXPECT_NE(std::strstr(r.error().message(), "interface name"), nullptr);
        }
    }
    EXPECT_TRUE(parseCandumpLine("(1700000000.123456) vcan-1_x 305#00"));
}

TEST(Candump, WriterWritesParseableLinesWithoutHeap) {
    const std::string path = testing::TempDir() + "/pickline-candump.log";
    auto w = CandumpWriter::open(path.c_str(), "can0");
    ASSERT_TRUE(w) << w.error().message();
    CanFrame f;
    f.id = 0x303;
    f.length = 8;
    ASSERT_TRUE(w->write(f, 1));
    test::AllocationGuard guard;
    for (int i = 0; i < 100; ++i) {
        f.data[0] = static_cast<std::uint8_t>(i);
        ASSERT_TRUE(w->write(f, 1000 + i));
    }
    EXPECT_EQ(guard.total(), 0u);
    std::ifstream in(path);
    std::string line;
    int count = 0;
    while (std::getline(in, line)) {
        ASSERT_TRUE(parseCandumpLine(line)) << line;
        ++count;
    }
    EXPECT_EQ(count, 101);
    std::remove(path.c_str());
}

}  // namespace
}  // namespace pickline
