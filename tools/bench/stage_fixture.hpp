// Start-up as the firmware does it, for one benchmarked stage: configure on a sizing arena, one
// allocation of exactly that size, configure again on it. The stage then runs allocation-free.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <memory>

#include "algorithms/core/arena.hpp"
#include "algorithms/core/error.hpp"

namespace pickline::bench {

// Calls configure(Arena&) -> Status twice; exits with the message if either fails (a benchmark
// of a stage that cannot start measures nothing).
template <typename Configure>
std::unique_ptr<Arena> configureTwice(const char* what, Configure&& configure) {
    Arena sizing = Arena::sizing();
    Status s = configure(sizing);
    if (s) {
        auto arena = Arena::create(sizing.used() + 64);
        if (!arena) {
            std::fprintf(stderr, "pickline-bench: %s: %s\n", what, arena.error().message());
            std::exit(1);
        }
        auto owned = std::make_unique<Arena>(std::move(*arena));
        s = configure(*owned);
        if (s) {
            owned->freeze();
            return owned;
        }
    }
    std::fprintf(stderr, "pickline-bench: %s: %s\n", what, s.error().message());
    std::exit(1);
}

}  // namespace pickline::bench
