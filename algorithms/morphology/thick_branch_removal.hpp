// Removal of thick branches from a label map by local width in millimetres, so that a thin
// fruit-bearing twig that joins a main branch becomes a region of its own.
//
// Why (a departure from the litchi paper, which has no such step): the paper's fruitless-twig rule
// (Sec. II-B-2) keeps a whole 8-connected twig region when any of it touches fruit, and pruning
// then keeps the region's longest path. When fruit-bearing twigs grow from a main branch, which is
// also labelled twig, the joined region is kept and its longest path is the main branch, so the
// picking lines run along main branches. Fruit-bearing twigs are 2-6 mm thick and main branches
// 18-32 mm (scene generator defaults after the litchi paper's Fig. 5): width tells them apart.
//
//  1. distance to the nearest non-twig pixel for every twig pixel: a 3-4 chamfer transform
//     (integer, in thirds of a pixel; two raster passes), pixels outside the image count as
//     non-twig;
//  2. core pixels: half-width d * z / focal >= coreHalfWidth_mm, with z from the caller's depth
//     lookup at that pixel (unknown depth: fallbackDepth_mm); only pixels whose d reaches the
//     width at the far end of the range are looked up;
//  3. the thick region is reconstructed from the cores: every pixel within a core's own distance
//     (plus marginPx) of it, a max-plus chamfer propagation R(p) = max(R(q) - w(p, q)) in two
//     passes seeded with R(core) = d(core) + margin; this is the union of the cores' inscribed
//     discs, so the whole branch goes, edges included, not just its centre;
//  4. twig pixels of the thick region become `replaceLabel`; everything else is copied.
//
// The raster passes run row by row: the three terms from the row before are independent across
// the row and vectorise; the term along the row is then a short scalar scan (splitPasses; the
// plain passes are kept as the reference). min and max are associative, so both give the same.
// The split form also works per row only over the columns the reach can have reached (the cores'
// columns and the neighbouring row's range, carried along the row while it lasts), and fuses the
// passes into three sweeps over the rows (process() in the .cpp), each row's steps done while it
// is in cache.
//
// O(pixels), fixed memory (two uint16 planes, padded by one pixel). Integer arithmetic except the
// width test (float, fixed order): bit-identical on x86_64 and aarch64.
#pragma once

#include <cstdint>
#include <span>

#include "algorithms/core/arena.hpp"
#include "algorithms/core/error.hpp"
#include "algorithms/core/image_view.hpp"
#include "algorithms/core/labels.hpp"

namespace pickline::morphology {

struct ThickBranchParams {
    // Half-width at which a twig pixel is a main-branch core, mm. Fruit-bearing twigs are at most
    // 6 mm thick (half 3), main branches at least 18 mm (half 9); 5 mm sits between with room for
    // the chamfer's error and segmentation blur. Pipeline choice (not in the litchi paper).
    float coreHalfWidth_mm = 5.0f;
    // Extra pixels removed around the inscribed discs, for the blurred edge of the branch.
    int marginPx = 1;
    // Depth used when the lookup knows none: the near end of the working range (litchi paper
    // Sec. II-B-3, 550 mm) makes a pixel look thinnest, so unknown depth never removes a twig.
    float fallbackDepth_mm = 550.0f;
    float farDepth_mm = 1200.0f;  // the working range's far end: bounds the pixels looked up
    // The nearest depth the lookup returns when it knows one (the working range's near end, when
    // the caller's depths are range-checked): a pixel that is a core at this depth is one at any,
    // and is not looked up. 0: every candidate is looked up. Speed only; the output is the same.
    float nearDepth_mm = 0.0f;
    std::uint8_t twigLabel = kLabelTwig;
    std::uint8_t replaceLabel = kLabelBackground;
    // Each raster pass split per row into the terms from the previous row (independent across the
    // row: vectorised) and the one along the row (a short scalar scan), and the core search
    // skipping eight pixels at a time below the far-end width. false: the plain passes and the
    // per-pixel core test, which tests hold the split form to. Same output either way.
    bool splitPasses = true;
};

struct ThickBranchStats {
    std::uint32_t corePixels = 0;
    std::uint32_t removedPixels = 0;
    std::uint32_t lookups = 0;
};

// Depth in mm at pixel (x, y) of the label map, 0 when unknown. Function pointer + context.
struct DepthLookup {
    const void* context = nullptr;
    float (*depthAt)(const void* context, int x, int y) = nullptr;
};

class ThickBranchRemoval {
public:
    // focal_px: focal length of the label map's grid (pixels), so mm per pixel = z / focal_px.
    Status configure(const ThickBranchParams& params, float focal_px, int maxWidth, int maxHeight,
                     Arena& arena) noexcept;
    // labels in, out: same size (may be the same memory). depth.depthAt may be null: every pixel
    // then uses fallbackDepth_mm.
    Status process(ConstLabelView labels, LabelView out, const DepthLookup& depth) noexcept;
    const ThickBranchStats& stats() const noexcept { return stats_; }

private:
    void zeroFrameRows() noexcept;
    void loadRow(ConstLabelView labels, int y) noexcept;
    void load(ConstLabelView labels) noexcept;
    void distanceTransform() noexcept;
    void distanceRowForward(int y) noexcept;
    void distanceRowBackward(int y) noexcept;
    float depthOf(const DepthLookup& depth, int x, int y) noexcept;
    void coresOfRow(int y, const DepthLookup& depth) noexcept;
    void findCores(const DepthLookup& depth) noexcept;
    void reconstruct() noexcept;
    void reachRow(int y, int from, int& prevLo, int& prevHi) noexcept;
    void outputRow(ConstLabelView labels, LabelView out, int y) noexcept;
    void clearReachRow(int y) noexcept;
    void processSplit(ConstLabelView labels, LabelView out, const DepthLookup& depth) noexcept;
    std::size_t index(int x, int y) const noexcept {
        return static_cast<std::size_t>(y + 1) * static_cast<std::size_t>(stride_) +
               static_cast<std::size_t>(x + 1);
    }

    ThickBranchParams params_{};
    float focal_px_ = 1.0f;
    int maxWidth_ = 0, maxHeight_ = 0;
    int width_ = 0, height_ = 0, stride_ = 0;
    std::span<std::uint16_t> dist_;   // chamfer distance (thirds of a pixel), 0 off the twig
    std::span<std::uint16_t> reach_;  // reconstruction value; > 0 inside the thick region; all 0
                                      // between frames
    std::span<std::int32_t> rowLo_;   // per row: columns [lo, hi] outside which reach is 0
    std::span<std::int32_t> rowHi_;
    std::span<std::int32_t> twigLo_;  // per row: columns [lo, hi] holding its twig pixels
    std::span<std::int32_t> twigHi_;
    ThickBranchStats stats_;
};

}  // namespace pickline::morphology
