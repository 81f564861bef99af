// Resizing a colour frame to a network's input size without allocating: separable resampling
// through per-axis tap tables carved from the arena in configure(). cv::resize would do the same
// work but allocates its coefficient tables on every call (AutoBuffer) beyond small sizes.
//
// The modes of a model card's input.resize, each as OpenCV and PyTorch define it:
//   nearest  source index floor(o * N / n)                  (cv::INTER_NEAREST, torch "nearest")
//   linear   pixel centres aligned, edges clamped            (cv::INTER_LINEAR, align_corners=False)
//   area     the mean over the source box [o*N/n, (o+1)*N/n) with fractional edge weights
//            (cv::INTER_AREA when shrinking; when enlarging it is a box filter)
// Sums run in float in a fixed order and round to the nearest level, so results are the same
// on x86_64 and aarch64; they may differ from cv::resize's fixed-point sums by one level.
#pragma once

#include <cstdint>
#include <span>

#include "algorithms/core/arena.hpp"
#include "algorithms/core/error.hpp"
#include "algorithms/core/image_view.hpp"
#include "algorithms/segmentation/dnn/model_card.hpp"

namespace pickline::segmentation {

// One axis: for each output index, `taps` source indices from first[o] (clamped into the source)
// with their weights (summing to 1).
struct ResampleAxis {
    int taps = 0;
    std::span<std::int32_t> first;
    std::span<float> weight;  // output index * taps + tap

    // Taps an axis of `source` -> `target` samples needs in `kind`.
    static int tapsFor(ResizeKind kind, int source, int target) noexcept;
    Status configure(ResizeKind kind, int source, int target, Arena& arena, const char* name) noexcept;
};

class ColourResampler {
public:
    // Frames of sourceWidth x sourceHeight to targetWidth x targetHeight.
    Status configure(ResizeKind kind, int sourceWidth, int sourceHeight, int targetWidth, int targetHeight,
                     Arena& arena) noexcept;
    // `target` is targetWidth x targetHeight, packed; `source` must have the configured size.
    Status run(ConstColourView source, std::span<Rgb8> target) noexcept;

    int targetWidth() const noexcept { return targetWidth_; }
    int targetHeight() const noexcept { return targetHeight_; }

private:
    int sourceWidth_ = 0;
    int sourceHeight_ = 0;
    int targetWidth_ = 0;
    int targetHeight_ = 0;
    ResampleAxis x_;
    ResampleAxis y_;
    std::span<float> row_;  // one target row, 3 floats a pixel
};

}  // namespace pickline::segmentation
