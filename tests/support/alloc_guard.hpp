// Counts heap allocations in a scope, so that tests can prove a per-frame path allocates nothing.
//
// In ordinary builds malloc, calloc, realloc, aligned_alloc, posix_memalign, memalign, valloc and
// every form of operator new are interposed in the test executable (this works the same under
// qemu-aarch64). Under AddressSanitizer, which owns malloc, the sanitizer's allocation hook counts
// instead; it sees every allocation but cannot tell the kinds apart (all land in `hooked`).
// Counts cover every thread of the process.
#pragma once

#include <cstdint>

namespace pickline::test {

struct AllocationCounts {
    std::uint64_t malloc = 0;
    std::uint64_t calloc = 0;
    std::uint64_t realloc = 0;
    std::uint64_t aligned = 0;      // aligned_alloc, posix_memalign, memalign, valloc
    std::uint64_t operatorNew = 0;  // every operator new / new[], plain, nothrow or aligned
    std::uint64_t hooked = 0;       // sanitizer builds: every allocation of any kind

    std::uint64_t total() const noexcept {
        return malloc + calloc + realloc + aligned + operatorNew + hooked;
    }
};

// True when the counts come from the sanitizer hook (kinds not told apart).
bool allocationCountsFromSanitizer() noexcept;

class AllocationGuard {
public:
    AllocationGuard() noexcept;
    AllocationGuard(const AllocationGuard&) = delete;
    AllocationGuard& operator=(const AllocationGuard&) = delete;

    // Allocations since construction (or the last restart()).
    AllocationCounts counts() const noexcept;
    std::uint64_t total() const noexcept { return counts().total(); }
    void restart() noexcept;

private:
    AllocationCounts start_;
};

}  // namespace pickline::test
