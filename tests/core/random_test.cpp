#include "algorithms/core/random.hpp"

#include <array>

#include <gtest/gtest.h>

namespace pickline {
namespace {

TEST(Random, SameSeedSameSequence) {
    Random a(42), b(42);
    for (int i = 0; i < 100; ++i) EXPECT_EQ(a.next(), b.next());
}

// Golden values: x86_64 and the aarch64 build under qemu must both give exactly these.
TEST(Random, GoldenSequenceIsPortable) {
    Random g(1);
    EXPECT_EQ(g.next(), 0xb3f2af6d0fc710c5ULL);
    EXPECT_EQ(g.next(), 0x853b559647364ceaULL);
    EXPECT_EQ(g.below(1000), 574u);
    EXPECT_EQ(g.uniform(), 0x1.90b871ef099a8p-2);
    EXPECT_EQ(g.normalish(), 0x1.b1a88ee08849p+0);
}

TEST(Random, BelowStaysInRangeAndCoversIt) {
    Random g(7);
    std::array<int, 10> hist{};
    for (int i = 0; i < 10000; ++i) {
        const std::uint32_t v = g.below(10);
        ASSERT_LT(v, 10u);
        ++hist[v];
    }
    for (int h : hist) EXPECT_GT(h, 800);
    for (int i = 0; i < 1000; ++i) {
        const double u = g.uniform();
        ASSERT_GE(u, 0.0);
        ASSERT_LT(u, 1.0);
    }
}

}  // namespace
}  // namespace pickline
