// Zhang-Suen thinning on a bit plane: 64 pixels a word, both sub-iterations' deletion tests
// evaluated for a whole word at once with shifts and boolean operations (the vector kernel of
// ZhangSuenThinning; its scalar reference is the table-driven form in zhang_suen.cpp).
//
// The tests of a pixel P1 with neighbours P2..P9 (north, then clockwise) become word operations:
//   A == 1        exactly one of the eight transitions ~Pk & Pk+1 (P9 -> P2 closing the ring);
//   2 <= B <= 6   given A == 1 the foreground neighbours are one run around the ring, so B >= 2
//                 is "some ring-adjacent pair both set" and B <= 6 "some ring-adjacent pair both
//                 clear";
//   rule 1        ~(P4 & P6 & (P2 | P8)),  rule 2  ~(P2 & P8 & (P4 | P6)).
// Neighbour words are the rows above and below and the row itself shifted by one bit, with the
// neighbouring words' edge bits carried in; each row has a zero word at both ends and the plane a
// zero row above and below (pixels outside the image are background).
//
// After the two first sub-iterations only words whose 3x3 block of words changed in the previous
// two sub-iterations are evaluated (a verdict under a rule can change only when the neighbourhood
// changed since that rule last ran), tracked by one byte per word; words with no foreground are
// skipped. Deletions of a row are applied one row late, once the next row has read the old one,
// so every verdict of a sub-iteration sees the image as it was at its start, as Zhang and Suen's
// parallel definition requires.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "algorithms/core/arena.hpp"
#include "algorithms/core/error.hpp"
#include "algorithms/core/image_view.hpp"

namespace pickline::skeleton {

class ZhangSuenBitplane {
public:
    struct Result {
        int subIterations = 0;
        std::uint32_t deleted = 0;
        bool converged = false;
    };

    Status configure(int maxWidth, int maxHeight, Arena& arena) noexcept;
    // maxSubIterations: 0 = until stable. mask: non-zero = foreground; skeleton 0/1 of the same
    // size (checked by the caller; may be the same memory as mask).
    Result process(ConstLabelView mask, LabelView skeleton, int maxSubIterations) noexcept;
    int maxWidth() const noexcept { return maxWidth_; }
    int maxHeight() const noexcept { return maxHeight_; }

private:
    void load(ConstLabelView mask) noexcept;
    void store(LabelView skeleton) const noexcept;
    std::uint32_t subIteration(int index) noexcept;
    std::uint32_t applyRow(int row, const std::uint64_t* del, bool any, std::uint8_t bit,
                           std::uint8_t keep) noexcept;

    int maxWidth_ = 0;
    int maxHeight_ = 0;
    int width_ = 0;
    int height_ = 0;
    std::size_t words_ = 0;           // words a row, the two zero words included
    std::span<std::uint64_t> plane_;  // (height + 2) rows of words_ words
    std::span<std::uint8_t> changed_; // per word: bit s & 1 = changed in sub-iteration s (last two)
    std::span<std::uint8_t> rowChanged_;  // the same per row
    std::span<std::uint8_t> active_;      // one row: words to evaluate this sub-iteration
    std::span<std::uint64_t> deletions_;  // two rows of deletion masks, applied a row late
};

}  // namespace pickline::skeleton
