// Burr (spur) removal on a one-pixel skeleton: litchi paper Sec. II-B-2, "skeleton extraction and
// burr removal", done with the paper's feature points (Fig. 6-a): an end point has SUM = 1
// skeleton neighbours, a corner point 2, a branch point 3..8.
//
// A spur is the chain of pixels from an end point through corner points up to (not including) the
// first branch point. Thinning leaves small clusters of branch points that are no fork: an
// L-shaped corner triangle in a line, or the pixels where a side branch meets a line. So the branch
// point is judged by its cluster (the 8-connected branch points around it, at most
// kMaxClusterPixels): the chain is a spur only if two or more separate lines leave the cluster
// besides the chain; a chain that ends at an L-corner is the main line itself and is kept. The
// branch point belongs to the spur when, without the chain, it joins nothing (its remaining
// neighbours touch each other: where a side branch meets a line square-on); the spur's length
// counts it then. A spur shorter than maxSpurLength pixels is removed.
//
// Spurs are removed shortest first, each re-checked just before removal, so at a fork with two
// short arms only the shorter goes and the other becomes part of the line. Rounds repeat until
// nothing changes or maxRounds: removing a spur can leave a side branch that is itself a short spur.
//
// A chain that ends at another end point is a whole component (a simple path); it is kept unless it
// is shorter than minComponentLength.
#pragma once

#include <cstdint>
#include <span>

#include "algorithms/core/arena.hpp"
#include "algorithms/core/error.hpp"
#include "algorithms/core/image_view.hpp"
#include "algorithms/skeleton/padded_mask.hpp"

namespace pickline::skeleton {

struct BurrRemovalParams {
    // Spurs with fewer pixels than this are burrs. The paper gives no length (it cites the
    // textbook spur removal, ref. [45]); 10 px is about three twig widths at 1 m on a Kinect V2.
    int maxSpurLength = 10;
    // Rounds of removal; each removes the spurs visible at its start.
    int maxRounds = 8;
    // Isolated simple paths with fewer pixels are removed too; 0 keeps every component.
    int minComponentLength = 0;
};

struct BurrRemovalStats {
    int rounds = 0;
    std::uint32_t spursRemoved = 0;
    std::uint32_t componentsRemoved = 0;
    std::uint32_t pixelsRemoved = 0;
    bool stable = false;  // false when maxRounds ended it with spurs left
};

class BurrRemoval {
public:
    Status configure(const BurrRemovalParams& params, int maxWidth, int maxHeight,
                     Arena& arena) noexcept;
    // skeleton: non-zero = skeleton pixel; out: 0/1, same size (may be the same memory).
    Status process(ConstLabelView skeleton, LabelView out) noexcept;
    const BurrRemovalStats& stats() const noexcept { return stats_; }

private:
    enum class ChainEnd : std::uint8_t { kLong, kFork, kTriangle, kComponent };
    struct Chain {
        ChainEnd end = ChainEnd::kLong;
        std::uint32_t length = 0;  // pixels to remove: the chain, end point included (+ junction)
        std::uint32_t junction = 0;  // the branch point after the chain (kFork, kTriangle)
        std::uint32_t last = 0;      // the chain's last pixel
    };
    static constexpr int kMaxClusterPixels = 32;
    static constexpr int kMaxExitPixels = 64;
    struct Candidate {
        std::uint32_t index;
        std::uint32_t length;
    };

    Chain trace(std::uint32_t start) noexcept;
    bool isFork(std::uint32_t junction, std::uint32_t last) noexcept;
    bool removable(const Chain& chain) const noexcept;
    void erase(std::uint32_t start, std::uint32_t length) noexcept;
    std::uint32_t collect() noexcept;
    bool runRound() noexcept;

    BurrRemovalParams params_;
    std::uint32_t traceLimit_ = 0;
    PaddedMask image_;
    std::span<Candidate> candidates_;
    std::span<std::uint32_t> sorted_;
    std::span<std::uint32_t> lengthCounts_;
    std::uint32_t cluster_[kMaxClusterPixels] = {};
    std::uint32_t exits_[kMaxExitPixels] = {};
    std::uint8_t exitGroup_[kMaxExitPixels] = {};
    BurrRemovalStats stats_;
};

}  // namespace pickline::skeleton
