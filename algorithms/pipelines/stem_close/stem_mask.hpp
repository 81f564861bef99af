// The fruit-bearing stem's mask (litchi long/close paper Sec. 3.3.3 step 4): the part of the chosen
// bunch's mask above the main bifurcate stem, binarised.
//
// "Above" is the rows above the fork mask's top row (image y grows downward), across the bunch's
// box: the fork itself stays out, and what joins it from above is the stem it hangs from. When the
// part above breaks into pieces (the paper's "intermittent" case, Sec. 3.3.3: a mask cut by leaves
// or segmentation gaps, where "the longest section was selected as the reference line"), the
// piece that meets the fork is kept: on the row just above the fork's top row, the piece pixel
// nearest the fork's centre column decides (a bunch instance merged with a touching neighbour also
// holds the neighbour's stem, which may be the larger piece; the stem the fork hangs from is the one
// joining it). When no piece reaches that row (a break right above the fork), the largest
// 8-connected piece is kept (a stem of even width: the longest); ties go to the piece whose centre
// is nearest the top centre of the fork. Pieces are counted so that the caller can flag it.
//
// Output: a 0/1 mask of the kept piece over its own bounding box, whose (0, 0) is colour pixel
// (x0(), y0()); the stages after it work on no more than the stem. configure() carves the box
// buffer and the labelling; process() never allocates.
#pragma once

#include <cstdint>
#include <span>

#include "algorithms/core/arena.hpp"
#include "algorithms/core/error.hpp"
#include "algorithms/core/image_view.hpp"
#include "algorithms/morphology/connected_components.hpp"
#include "algorithms/segmentation/instances.hpp"

namespace pickline::pipelines {

struct StemMaskParams {
    // A kept piece with fewer pixels is no stem: an empty stem mask. Pipeline choice: a 4 mm stem
    // at 100-200 mm is 20-40 px wide on a 1280x720 colour image; 50 px is a sliver.
    std::uint32_t minPixels = 50;
    std::uint32_t maxPieces = 256;  // pieces labelled; more are counted as dropped
    // Keep the piece meeting the fork (above); false: always the largest piece. Pipeline choice.
    bool pieceAtFork = true;
};

struct StemMaskStats {
    std::uint32_t abovePixels = 0;  // bunch pixels above the fork
    std::uint32_t pieces = 0;       // 8-connected pieces of them
    std::uint32_t keptPixels = 0;   // of the kept piece; 0 when none
    int cutRow = 0;                 // the fork's top row: the part is the rows above it
    bool empty = true;              // no piece of at least minPixels
    bool atFork = false;            // the kept piece meets the fork's top row
};

class StemMask {
public:
    Status configure(const StemMaskParams& params, int maxWidth, int maxHeight,
                     Arena& arena) noexcept;

    // bunch, fork: colour-image instances (the fork inside the bunch). Fills mask().
    Expected<StemMaskStats> process(const segmentation::InstanceMask& bunch,
                                    const segmentation::InstanceMask& fork) noexcept;

    ConstLabelView mask() const noexcept { return mask_; }
    int x0() const noexcept { return x0_; }
    int y0() const noexcept { return y0_; }

private:
    StemMaskParams params_{};
    int maxWidth_ = 0, maxHeight_ = 0;
    morphology::ConnectedComponents pieces_;
    std::span<std::uint8_t> storage_;
    LabelView mask_;
    int x0_ = 0, y0_ = 0;
};

}  // namespace pickline::pipelines
