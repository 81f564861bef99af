// Pairing depth and colour frames of two free-running V4L2 nodes by their driver timestamps.
// Each node delivers frames in time order; with one frame of each in hand, either they are
// within the tolerance of each other (a pair), or the older one can never be paired (the other
// node's next frame is later still) and is dropped. With a tolerance below half the frame period
// (validateConfig checks it) the pair found is also the nearest one.
#pragma once

#include <cstdint>

namespace pickline {

enum class PairDecision : std::uint8_t {
    kPair,         // |depth - colour| <= tolerance
    kDropDepth,    // depth is older by more than the tolerance
    kDropColour,   // colour is older by more than the tolerance
};

constexpr PairDecision decidePair(std::int64_t depth_us, std::int64_t colour_us,
                                  std::int64_t tolerance_us) noexcept {
    const std::int64_t gap_us = depth_us - colour_us;
    if (gap_us > tolerance_us) return PairDecision::kDropColour;
    if (-gap_us > tolerance_us) return PairDecision::kDropDepth;
    return PairDecision::kPair;
}

}  // namespace pickline
