// Pruning at branch points, litchi paper Sec. II-B-2, Fig. 6-e and the pseudocode of Fig. 7: every
// branch point (SUM > 2 skeleton neighbours) is turned into a corner point (SUM = 2) by deleting
// the SUM - 2 neighbours with the smallest RTO, so that each connected region keeps its main
// branch only.
//
// For a neighbour q at FLAG position k of branch point P, RTO{FLAG(k)} = min(a, b) / max(a, b)
// where, with q removed, a is the pixel count of the part still connected to P and b the count of
// everything else of the region (0 when removing q splits nothing). Deleting q removes q and the
// part it cuts off from P.
//
// Where the pseudocode is ambiguous we chose:
//  - Order: branch points are visited in MATLAB's linear order, down each column and then column
//    by column ("first by row and then by column"); in Fig. 6-e this makes C1 the first branch
//    point. Deletions at one branch point are seen by the later ones; a pixel already deleted is
//    skipped. SUM only falls, so only the pixels that were branch points at the start are visited.
//  - RTO per neighbour: the pseudocode's `temp = Img` precedes the loop, but the worked example's
//    ratios (3/7, 1/9, 2/8, each summing to the 10 other pixels) need each neighbour removed on
//    its own, from the unchanged region.
//  - More than two parts: removing q can split the region into three or more; `a` is P's part and
//    `b` the sum of the others (for two parts this is exactly the paper's ratio).
//  - What is deleted: the text deletes "the region with a small number of pixels"; we delete the
//    part cut off from P, which is that region whenever it is the smaller, and which keeps P (never
//    the other way round: P must become a corner point, and deleting P's own part would remove P).
//  - Ties: the pseudocode deletes every neighbour whose RTO equals one of the smallest SUM - 2
//    values, which with ties can delete more (down to an isolated P). We sort by RTO and then by
//    FLAG position and delete exactly the first SUM - 2.
// Ratios are compared exactly, as fractions of integers.
//
// Cost: a neighbour whose remaining neighbours touch each other around it (a corner of an L-shaped
// triangle, say) cannot split anything and gets RTO = 0 without a search. For the others two
// breadth-first searches run in lock step over the region's pixels, one from P and one from q's
// neighbours on the far side, and stop as soon as one side is exhausted: its count is exact, the
// other is the region's size (kept per region) minus it minus one. A short side branch costs its
// own length, not the whole region. If the searches meet (q is on a loop), a whole-region search
// decides. Memory: the padded mask, visit stamps, region labels and two queues, all sized at
// configure().
#pragma once

#include <cstdint>
#include <span>

#include "algorithms/core/arena.hpp"
#include "algorithms/core/error.hpp"
#include "algorithms/core/image_view.hpp"
#include "algorithms/skeleton/padded_mask.hpp"

namespace pickline::skeleton {

enum class PruningScanOrder : std::uint8_t {
    kColumnMajor,  // the paper's MATLAB order (Fig. 7 over bwlabel's image)
    kRowMajor,     // raster order
};

struct BranchPruningParams {
    // Order in which branch points are visited; litchi paper Sec. II-B-2 ("the search is conducted
    // first by row and then by column").
    PruningScanOrder scanOrder = PruningScanOrder::kColumnMajor;
    // Lock-step searches bounded by the smaller side (see above). false: every search floods the
    // whole region, the plain form that tests hold the bounded one to. Same output either way.
    bool boundedSearch = true;
};

// One branch point's neighbour, as Fig. 6-e reports it.
struct BranchNeighbour {
    int flag = 0;                 // FLAG position 1..9 (Fig. 6-b)
    std::uint32_t ownPart = 0;    // pixels still connected to P with this neighbour removed (a)
    std::uint32_t otherPart = 0;  // pixels cut off from P (b)
};

struct BranchPruningStats {
    std::uint32_t branchPoints = 0;     // branch points pruned
    std::uint32_t pixelsRemoved = 0;
    std::uint32_t floodFills = 0;       // searches run to measure RTO or delete a part
    std::uint32_t searchesMet = 0;      // bounded searches that met around a loop
    std::uint64_t pixelsVisited = 0;    // by all searches: the cost of pruning
};

class BranchPruning {
public:
    Status configure(const BranchPruningParams& params, int maxWidth, int maxHeight,
                     Arena& arena) noexcept;
    // skeleton: non-zero = skeleton pixel; pruned: 0/1, same size (may be the same memory).
    Status process(ConstLabelView skeleton, LabelView pruned) noexcept;
    const BranchPruningStats& stats() const noexcept { return stats_; }

    // The neighbours of the first branch point that process() pruned (in FLAG order), for tests
    // and diagnostics; count 0 when there was none.
    std::span<const BranchNeighbour> firstBranchPoint() const noexcept {
        return {first_, firstCount_};
    }

private:
    struct Split {
        std::uint32_t own;
        std::uint32_t other;
    };

    // Two searches from either side of a removed neighbour q (lockStep()).
    struct Sides {
        bool met = false;          // the sides are connected around q
        bool ownDone = false;      // P's side was exhausted first (else the far side was)
        std::uint32_t ownHead = 0, ownTail = 0, farHead = 0, farTail = 0;
        std::uint32_t ownStamp = 0, farStamp = 0;
    };

    void collectBranchPoints() noexcept;
    void labelRegion(std::uint32_t seed, std::uint32_t stamp) noexcept;
    void pruneAt(std::uint32_t p) noexcept;
    Split measure(std::uint32_t p, std::uint32_t q) noexcept;
    Split measureWhole(std::uint32_t p, std::uint32_t q) noexcept;
    void remove(std::uint32_t p, std::uint32_t q) noexcept;
    void removeWhole(std::uint32_t p, std::uint32_t q, unsigned code) noexcept;
    Sides lockStep(std::uint32_t p, std::uint32_t q, unsigned code) noexcept;
    // Pops up to `steps` pixels of one side's queue, growing it; sets met when it touches the
    // other side. Returns the new head.
    std::uint32_t expandSide(std::uint32_t* queue, std::uint32_t head, std::uint32_t& tail,
                             std::uint32_t steps, std::uint32_t own, std::uint32_t other,
                             std::uint32_t q, bool& met) noexcept;
    std::uint32_t flood(std::uint32_t seed, bool erase) noexcept;
    std::uint32_t nextStamp() noexcept;

    BranchPruningParams params_;
    PaddedMask image_;
    std::span<std::uint32_t> stamps_;
    std::span<std::uint32_t> stack_;     // whole-region searches; the own side of lockStep()
    std::span<std::uint32_t> farQueue_;  // the far side of lockStep()
    std::span<std::uint32_t> regionOf_;  // region label per pixel (padded), bounded searches only
    std::span<std::uint32_t> regionSize_;
    std::span<std::uint32_t> branchPoints_;
    std::span<std::uint32_t> ordered_;
    std::span<std::uint32_t> columnCounts_;
    std::uint32_t branchCount_ = 0;
    std::uint32_t regionCount_ = 0;
    std::uint32_t stamp_ = 0;
    BranchPruningStats stats_;
    BranchNeighbour first_[8] = {};
    std::size_t firstCount_ = 0;
};

}  // namespace pickline::skeleton
