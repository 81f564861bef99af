// Coverage for libFuzzer from GCC's instrumentation (the `fuzz` preset, cmake/PicklineOptions.cmake).
// GCC's -fsanitize-coverage=trace-pc calls __sanitizer_cov_trace_pc() at the start of every basic
// block; libFuzzer (LLVM 14) no longer reads that hook itself, but it does read 8-bit counter
// arrays a module registers. So each call marks the edge from the previous block to this one
// (their return addresses, mixed) in one such array, as AFL-style fuzzers count edges; libFuzzer
// takes a new counter, or a counter in a new power-of-two bucket, as new coverage. The fuzz
// executables link with --allow-multiple-definition so that this definition of the hook replaces
// libFuzzer's own, which only prints that GCC is unsupported.
// This file must not be instrumented itself (the hook would call itself): the attributes say so.
#include <cstddef>
#include <cstdint>

extern "C" void __sanitizer_cov_8bit_counters_init(std::uint8_t* start, std::uint8_t* stop);

namespace {

constexpr std::size_t kEdges = std::size_t{1} << 18;  // collisions stay rare for the code under test
alignas(64) std::uint8_t gCounters[kEdges];
thread_local std::uintptr_t tPrevious = 0;

struct Registration {
    Registration() { __sanitizer_cov_8bit_counters_init(gCounters, gCounters + kEdges); }
};
const Registration gRegistration;

}  // namespace

extern "C" __attribute__((no_sanitize_coverage, no_sanitize_address, no_sanitize_undefined)) void
__sanitizer_cov_trace_pc() {
    const auto pc = reinterpret_cast<std::uintptr_t>(__builtin_return_address(0));
    const std::uintptr_t here = (pc * std::uintptr_t{0x9E3779B97F4A7C15u}) >> 40;
    const std::size_t edge = (here ^ tPrevious) & (kEdges - 1);
    tPrevious = here >> 1;
    ++gCounters[edge];
}

// GCC's trace-cmp also reports floating-point comparisons, which libFuzzer has no hook for: they
// give no guidance and are ignored.
extern "C" __attribute__((no_sanitize_coverage)) void __sanitizer_cov_trace_cmpf(float, float) {}
extern "C" __attribute__((no_sanitize_coverage)) void __sanitizer_cov_trace_cmpd(double, double) {}
