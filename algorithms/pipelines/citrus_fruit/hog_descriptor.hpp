// Histogram of oriented gradients (Dalal & Triggs 2005) of one 32x32 colour patch, the gradient
// feature of the citrus paper (Sec. 2.2.4.1): 8x8-pixel cells, 16x16-pixel blocks (2x2 cells)
// every 8 pixels (3x3 blocks), 9 unsigned orientation bins: 9 blocks x 4 cells x 9 bins = 324.
//
// The computation follows OpenCV's HOGDescriptor with that geometry and its defaults (no gamma
// correction, window sigma (16 + 16) / 8 = 4, L2-Hys at 0.2), so that a model trained on either
// descriptor reads the other; a test compares the two. In detail:
//   - gradient [-1 0 1] in x and y per channel, mirrored at the patch border (reflect-101, so the
//     border's normal derivative is 0); per pixel the channel with the largest magnitude
//     (ties to the lower channel index, as OpenCV's SSE2/NEON path);
//   - orientation in [0, 180) deg split linearly between the two nearest of 9 bins (centres at
//     10, 30, ..., 170 deg);
//   - each pixel of a block votes into the cells around it with bilinear (tent) weights between
//     the cell centres, times a Gaussian of its distance to the block centre;
//   - each block histogram: L2 normalised (plus 0.1 per value), clipped at 0.2, L2 normalised again;
//   - layout as OpenCV's: blocks column by column, cells inside a block column by column.
// Arithmetic is float32 in a fixed order; the angle is double atan2 (glibc's is correctly
// rounded on every target), so the descriptor is the same on x86_64 and aarch64. OpenCV's fast
// atan2 differs from it by about 1e-4 rad, which moves values by up to about 2e-4 (the test allows
// 5e-4).
#pragma once

#include <array>
#include <cstdint>
#include <span>

#include "algorithms/core/image_view.hpp"

namespace pickline::pipelines {

class HogDescriptor {
public:
    static constexpr int kWindow = 32;
    static constexpr int kCell = 8;
    static constexpr int kBlock = 16;
    static constexpr int kStride = 8;
    static constexpr int kBins = 9;
    static constexpr int kBlocksPerSide = (kWindow - kBlock) / kStride + 1;      // 3
    static constexpr int kCellsPerBlock = (kBlock / kCell) * (kBlock / kCell);  // 4
    static constexpr int kBlockValues = kCellsPerBlock * kBins;                 // 36
    static constexpr int kSize = kBlocksPerSide * kBlocksPerSide * kBlockValues;  // 324

    // Precomputes the per-pixel block weights. Cheap; no allocation.
    HogDescriptor() noexcept;

    // The descriptor of a kWindow x kWindow RGB patch (rows `stride` pixels apart).
    void compute(const Rgb8* patch, int stride, std::span<float, kSize> out) const noexcept;

private:
    // For each pixel of a block: the Gaussian weight times the tent weight into each of its 4
    // cells (0 where the pixel does not reach the cell).
    std::array<std::array<float, kCellsPerBlock>, kBlock * kBlock> weights_{};
};

}  // namespace pickline::pipelines
