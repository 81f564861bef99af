#include "tests/support/alloc_guard.hpp"

#include <cstdlib>
#include <memory>
#include <new>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace pickline::test {
namespace {

// Keeps the optimiser from removing an allocation whose result is never used.
void* volatile gSink = nullptr;

template <typename F>
AllocationCounts countIn(F&& f) {
    AllocationGuard guard;
    f();
    return guard.counts();
}

TEST(AllocationGuard, QuietCodeCountsZero) {
    int stack[64] = {};
    const auto c = countIn([&] {
        for (int i = 0; i < 64; ++i) stack[i] = i * i;
        gSink = stack;
    });
    EXPECT_EQ(c.total(), 0u);
}

TEST(AllocationGuard, CatchesMalloc) {
    const auto c = countIn([] {
        gSink = std::malloc(32);
        std::free(gSink);
    });
    EXPECT_EQ(c.total(), 1u);
    if (!allocationCountsFromSanitizer()) {
        EXPECT_EQ(c.malloc, 1u);
    }
}

TEST(AllocationGuard, CatchesCalloc) {
    const auto c = countIn([] {
        gSink = std::calloc(4, 8);
        std::free(gSink);
    });
    EXPECT_GE(c.total(), 1u);
    if (!allocationCountsFromSanitizer()) {
        EXPECT_EQ(c.calloc, 1u);
    }
}

TEST(AllocationGuard, CatchesRealloc) {
    void* p = std::malloc(8);
    const auto c = countIn([&] { p = std::realloc(p, 4096); });
    std::free(p);
    EXPECT_GE(c.total(), 1u);
    if (!allocationCountsFromSanitizer()) {
        EXPECT_EQ(c.realloc, 1u);
    }
}

TEST(AllocationGuard, CatchesAlignedAllocations) {
    const auto c = countIn([] {
        gSink = std::aligned_alloc(64, 128);
        std::free(gSink);
        void* q = nullptr;
        if (posix_memalign(&q, 64, 128) == 0) std::free(q);
    });
    EXPECT_EQ(c.total(), 2u);
    if (!allocationCountsFromSanitizer()) {
        EXPECT_EQ(c.aligned, 2u);
    }
}

TEST(AllocationGuard, CatchesEveryOperatorNew) {
    struct alignas(128) Wide {
        char bytes[128];
    };
    const auto c = countIn([] {
        int* a = new int(3);
        gSink = a;
        delete a;
        int* b = new int[10];
        gSink = b;
        delete[] b;
        int* n = new (std::nothrow) int(4);
        gSink = n;
        delete n;
        Wide* w = new Wide;
        gSink = w;
        delete w;
    });
    EXPECT_EQ(c.total(), 4u);
    if (!allocationCountsFromSanitizer()) {
        EXPECT_EQ(c.operatorNew, 4u);
    }
}

TEST(AllocationGuard, CatchesLibraryContainers) {
    const auto c = countIn([] {
        std::vector<int> v;
        v.push_back(1);
        std::string s(100, 'x');
        gSink = s.data();
        auto u = std::make_unique<double>(1.0);
        gSink = u.get();
    });
    EXPECT_GE(c.total(), 3u);
}

TEST(AllocationGuard, RestartForgetsEarlierAllocations) {
    AllocationGuard guard;
    gSink = std::malloc(16);
    std::free(gSink);
    EXPECT_EQ(guard.total(), 1u);
    guard.restart();
    EXPECT_EQ(guard.total(), 0u);
}

}  // namespace
}  // namespace pickline::test
