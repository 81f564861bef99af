#include "firmware/app/spsc_queue.hpp"

#include <thread>

#include <gtest/gtest.h>

namespace pickline {
namespace {

TEST(SpscIndexQueue, FifoUntilFullThenRefuses) {
    auto arena = Arena::create(4096);
    ASSERT_TRUE(arena);
    SpscIndexQueue q;
    ASSERT_TRUE(q.configure(3, *arena, "q"));
    EXPECT_EQ(q.capacity(), 3u);
    EXPECT_TRUE(q.empty());
    std::uint32_t v = 99;
    EXPECT_FALSE(q.pop(v));
    EXPECT_EQ(v, 99u);
    EXPECT_TRUE(q.push(10));
    EXPECT_TRUE(q.push(11));
    EXPECT_TRUE(q.push(12));
    EXPECT_FALSE(q.push(13));
    EXPECT_EQ(q.size(), 3u);
    ASSERT_TRUE(q.pop(v));
    EXPECT_EQ(v, 10u);
    EXPECT_TRUE(q.push(13));  // wraps around the storage
    for (std::uint32_t want : {11u, 12u, 13u}) {
        ASSERT_TRUE(q.pop(v));
        EXPECT_EQ(v, want);
    }
    EXPECT_FALSE(q.pop(v));
}

TEST(SpscIndexQueue, ZeroCapacityAndSizingArena) {
    Arena sizing = Arena::sizing();
    SpscIndexQueue q;
    EXPECT_FALSE(q.configure(0, sizing, "q"));
    ASSERT_TRUE(q.configure(4, sizing, "q"));
    EXPECT_EQ(sizing.used(), 5 * sizeof(std::uint32_t));
}

TEST(SpscIndexQueue, TwoThreadsSeeEveryIndexInOrder) {
    // Under qemu-user this two-thread handover has been seen to stall for many minutes on a
    // loaded two-core host; it runs on the host and under the sanitizers, and must run on a board.
#if defined(PICKLINE_UNDER_EMULATOR)
    GTEST_SKIP() << "two-thread stress test not run under the emulator";
#endif
    auto arena = Arena::create(4096);
    ASSERT_TRUE(arena);
    SpscIndexQueue q;
    ASSERT_TRUE(q.configure(4, *arena, "q"));
    constexpr std::uint32_t kCount = 20000;
    std::thread producer([&] {
        for (std::uint32_t i = 0; i < kCount;) {
            if (q.push(i)) {
                ++i;
            } else {
                std::this_thread::yield();  // emulators and loaded machines: let the consumer run
            }
        }
    });
    std::uint32_t expected = 0;
    bool inOrder = true;
    while (expected < kCount) {
        std::uint32_t v = 0;
        if (q.pop(v)) {
            inOrder = inOrder && v == expected;
            ++expected;
        } else {
            std::this_thread::yield();
        }
    }
    producer.join();
    EXPECT_TRUE(inOrder);
    EXPECT_TRUE(q.empty());
}

}  // namespace
}  // namespace pickline
