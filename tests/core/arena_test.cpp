#include "algorithms/core/arena.hpp"

#include <cstdint>
#include <cstring>
#include <string>

#include <gtest/gtest.h>

#include "tests/support/alloc_guard.hpp"

namespace pickline {
namespace {

TEST(Arena, HandsOutAlignedZeroedSpans) {
    auto arena = Arena::create(4096);
    ASSERT_TRUE(arena) << arena.error().message();
    auto a = arena->allocate<std::uint8_t>(3, "a");
    auto b = arena->allocate<float>(10, "b", 16);
    ASSERT_TRUE(a && b);
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(a->data()) % Arena::kDefaultAlignment, 0u);
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(b->data()) % 16, 0u);
    EXPECT_EQ(b->size(), 10u);
    for (float f : *b) EXPECT_EQ(f, 0.0f);
    EXPECT_GE(static_cast<const void*>(b->data()), static_cast<const void*>(a->data() + 3));
}

TEST(Arena, OverCapacityNamesTheBufferAndSizes) {
    auto arena = Arena::create(1024);
    ASSERT_TRUE(arena);
    auto big = arena->allocate<double>(1000, "dbscan.neighbours");
    ASSERT_FALSE(big);
    EXPECT_EQ(big.error().code(), ErrorCode::kCapacity);
    const std::string msg = big.error().message();
    EXPECT_NE(msg.find("dbscan.neighbours"), std::string::npos) << msg;
    EXPECT_NE(msg.find("8000"), std::string::npos) << msg;
    EXPECT_NE(msg.find("1024"), std::string::npos) << msg;
}

TEST(Arena, HugeCountDoesNotOverflow) {
    auto arena = Arena::create(1024);
    ASSERT_TRUE(arena);
    auto r = arena->allocate<std::uint64_t>(SIZE_MAX / 4, "huge");
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code(), ErrorCode::kCapacity);
}

TEST(Arena, ResetFrameKeepsPersistentBuffers) {
    auto arena = Arena::create(1 << 16);
    ASSERT_TRUE(arena);
    auto persistent = arena->allocate<int>(100, "persistent");
    ASSERT_TRUE(persistent);
    (*persistent)[0] = 42;
    arena->freeze();
    const std::size_t base = arena->used();
    auto scratch1 = arena->allocate<int>(1000, "scratch");
    ASSERT_TRUE(scratch1);
    arena->resetFrame();
    EXPECT_EQ(arena->used(), base);
    auto scratch2 = arena->allocate<int>(1000, "scratch");
    ASSERT_TRUE(scratch2);
    EXPECT_EQ(scratch1->data(), scratch2->data());
    EXPECT_EQ((*persistent)[0], 42);
    EXPECT_GE(arena->highWater(), base + 4000);
}

TEST(Arena, SizingPassPredictsTheRealPassExactly) {
    auto configure = [](Arena& a) -> bool {
        return a.allocate<std::uint8_t>(7, "x") && a.allocate<double>(13, "y", 8) &&
               a.allocate<float>(1000, "z") && a.allocate<char>(1, "w", 1);
    };
    Arena sizer = Arena::sizing();
    ASSERT_TRUE(sizer.isSizing());
    ASSERT_TRUE(configure(sizer));
    auto real = Arena::create(sizer.used());
    ASSERT_TRUE(real);
    ASSERT_TRUE(configure(*real));
    EXPECT_EQ(real->used(), sizer.used());
}

TEST(Arena, AllocationsMakeNoHeapCalls) {
    auto arena = Arena::create(1 << 20);
    ASSERT_TRUE(arena);
    arena->freeze();
    test::AllocationGuard guard;
    for (int frame = 0; frame < 100; ++frame) {
        auto s = arena->allocate<float>(1000, "frame");
        if (!s) break;
        arena->resetFrame();
    }
    EXPECT_EQ(guard.total(), 0u);
}

TEST(Arena, RejectsBadAlignmentAndZeroCapacity) {
    EXPECT_FALSE(Arena::create(0));
    auto arena = Arena::create(1024);
    ASSERT_TRUE(arena);
    EXPECT_FALSE(arena->allocateBytes(8, 3, "odd"));
    EXPECT_FALSE(arena->allocateBytes(8, 128, "too wide"));
}

}  // namespace
}  // namespace pickline
