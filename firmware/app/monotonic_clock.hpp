// CLOCK_MONOTONIC in microseconds and nanoseconds: the one clock of the frame loop and stage timers.
#pragma once

#include <time.h>

#include <cstdint>

namespace pickline {

inline std::int64_t monotonicNs() noexcept {
    timespec ts{};
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

inline std::int64_t monotonicUs() noexcept { return monotonicNs() / 1000; }

}  // namespace pickline
