// Zhang-Suen thinning (T. Y. Zhang, C. Y. Suen, "A fast parallel algorithm for thinning digital
// patterns", CACM 27(3), 1984) of a binary mask to one-pixel lines: litchi paper Sec. II-B-2,
// "skeleton extraction". Pixels outside the image count as background.
//
// Implementations with identical output:
//  - ZhangSuenReference: the textbook loop, every pixel of the image every sub-iteration, the
//    deletion conditions evaluated from their definition. The oracle for the fast ones.
//  - ZhangSuenThinning with Kernel::kVector (the default): the bit-plane kernel of
//    zhang_suen_bitplane.hpp, 64 pixels a word, only words whose neighbourhood changed revisited.
//  - ZhangSuenThinning with Kernel::kScalar, its scalar reference: a 256-entry table of the
//    conditions, a padded image read through row offsets, and after the first two full
//    sub-iterations only the neighbours of pixels deleted in the previous two sub-iterations are
//    revisited (a pixel's verdict under a rule can change only when its neighbourhood has changed
//    since that rule last looked at it).
#pragma once

#include <cstdint>
#include <span>

#include "algorithms/core/arena.hpp"
#include "algorithms/core/error.hpp"
#include "algorithms/core/image_view.hpp"
#include "algorithms/core/kernel.hpp"
#include "algorithms/skeleton/padded_mask.hpp"
#include "algorithms/skeleton/zhang_suen_bitplane.hpp"

namespace pickline::skeleton {

struct ZhangSuenParams {
    // Upper bound on full iterations (two sub-iterations each); the algorithm stops by itself long
    // before on any mask (each iteration peels one layer), this only bounds the worst case.
    // Not in the paper, which runs to convergence; 0 means until nothing changes.
    int maxIterations = 0;
    // The bit-plane kernel, or the table-driven scalar form it is checked against (identical
    // output; not in the paper).
    Kernel kernel = Kernel::kVector;
};

struct ZhangSuenStats {
    int subIterations = 0;        // sub-iterations run, the last ones deleting nothing
    std::uint32_t deleted = 0;    // pixels removed
    bool converged = false;       // false only when maxIterations stopped it
};

class ZhangSuenThinning {
public:
    Status configure(const ZhangSuenParams& params, int maxWidth, int maxHeight,
                     Arena& arena) noexcept;
    // mask: non-zero = foreground; skeleton: 0/1, same size (may be the same memory as mask).
    Status process(ConstLabelView mask, LabelView skeleton) noexcept;
    const ZhangSuenStats& stats() const noexcept { return stats_; }

private:
    std::uint32_t fullPass(unsigned ruleBit) noexcept;
    std::uint32_t incrementalPass(unsigned ruleBit, std::uint32_t from, std::uint32_t to,
                                  std::uint8_t stamp) noexcept;
    void deleteFrom(std::uint32_t from) noexcept;

    ZhangSuenParams params_;
    ZhangSuenBitplane bitplane_;  // Kernel::kVector
    PaddedMask image_;            // Kernel::kScalar, with deleted_
    std::span<std::uint32_t> deleted_;  // every pixel deleted, in order; sub-iterations are runs
    std::uint32_t deletedCount_ = 0;
    ZhangSuenStats stats_;
};

class ZhangSuenReference {
public:
    Status configure(const ZhangSuenParams& params, int maxWidth, int maxHeight,
                     Arena& arena) noexcept;
    Status process(ConstLabelView mask, LabelView skeleton) noexcept;
    const ZhangSuenStats& stats() const noexcept { return stats_; }

private:
    int at(int x, int y) const noexcept;
    bool deletable(int x, int y, int subIteration) const noexcept;

    ZhangSuenParams params_;
    std::span<std::uint8_t> image_;
    std::span<std::uint8_t> marks_;
    int maxWidth_ = 0;
    int maxHeight_ = 0;
    int width_ = 0;
    int height_ = 0;
    ZhangSuenStats stats_;
};

}  // namespace pickline::skeleton
