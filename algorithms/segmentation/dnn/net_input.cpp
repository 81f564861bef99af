#include "algorithms/segmentation/dnn/net_input.hpp"

#include <algorithm>
#include <cmath>

namespace pickline::segmentation {

InputPlacement placeInput(int colourWidth, int colourHeight, int inputWidth, int inputHeight,
                          bool letterbox) noexcept {
    if (!letterbox) return {inputWidth, inputHeight, 0, 0};
    const double r = std::min(static_cast<double>(inputWidth) / colourWidth,
                              static_cast<double>(inputHeight) / colourHeight);
    // std::nearbyint in the default rounding mode rounds half to even, as Python's round().
    const int w = std::clamp(static_cast<int>(std::nearbyint(colourWidth * r)), 1, inputWidth);
    const int h = std::clamp(static_cast<int>(std::nearbyint(colourHeight * r)), 1, inputHeight);
    return {w, h, (inputWidth - w) / 2, (inputHeight - h) / 2};
}

NetInput::NetInput(const ModelCard::Input& input) noexcept : input_(input) {
    for (int c = 0; c < 3; ++c) {
        const auto k = static_cast<std::size_t>(c);
        const auto scale = static_cast<float>(input.scale);
        const auto mean = static_cast<float>(input.mean[k]);
        const auto sd = static_cast<float>(input.stdDev[k]);
        for (int v = 0; v < 256; ++v) {
            // In float32, step by step, as the training tools do it (numpy float32 in
            // tools/segtrain), so that the network sees the very input it was checked on.
            normalise_[k][static_cast<std::size_t>(v)] = (static_cast<float>(v) * scale - mean) / sd;
        }
    }
}

Status NetInput::configure(int colourWidth, int colourHeight, bool letterbox, Arena& arena) noexcept {
    if (colourWidth <= 0 || colourHeight <= 0) {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument, "dnn: colour size %dx%d is empty", colourWidth,
                             colourHeight);
    }
    letterbox_ = letterbox;
    placement_ = placeInput(colourWidth, colourHeight, input_.width, input_.height, letterbox);
    const std::size_t content =
        static_cast<std::size_t>(placement_.contentWidth) * static_cast<std::size_t>(placement_.contentHeight);
    const std::size_t inPixels = static_cast<std::size_t>(input_.width) * static_cast<std::size_t>(input_.height);
    PICKLINE_TRY(resampler_.configure(input_.resize, colourWidth, colourHeight, placement_.contentWidth,
                                      placement_.contentHeight, arena));
    auto resized = arena.allocate<Rgb8>(content, "dnn.resized");
    if (!resized) return std::unexpected(resized.error());
    auto blob = arena.allocate<float>(3 * inPixels, "dnn.input_blob");
    if (!blob) return std::unexpected(blob.error());
    resized_ = *resized;
    blob_ = cv::Mat();
    if (!arena.isSizing()) {
        const int shape[4] = {1, 3, input_.height, input_.width};
        blob_ = cv::Mat(4, shape, CV_32F, blob->data());
        fillPadding();
    }
    return {};
}

// The letterbox border never changes: written once at configure().
void NetInput::fillPadding() noexcept {
    const std::size_t plane = static_cast<std::size_t>(input_.width) * static_cast<std::size_t>(input_.height);
    float* dst = blob_.ptr<float>();
    // Grey: the same level whatever the channel order.
    for (int c = 0; c < 3; ++c) {
        const float v = normalise_[static_cast<std::size_t>(c)][kLetterboxPad];
        std::fill(dst + static_cast<std::size_t>(c) * plane, dst + static_cast<std::size_t>(c + 1) * plane, v);
    }
}

Status NetInput::run(ConstColourView colour) noexcept {
    if (blob_.empty()) return PICKLINE_FAIL(ErrorCode::kInternal, "dnn: frame before configure on a real arena");
    PICKLINE_TRY(resampler_.run(colour, resized_));
    const std::size_t plane = static_cast<std::size_t>(input_.width) * static_cast<std::size_t>(input_.height);
    float* dst = blob_.ptr<float>();
    const bool bgr = input_.channelOrder == ChannelOrder::kBgr;
    // Network channel c takes R, G, B (rgb) or B, G, R (bgr); the tables are in network order.
    const float* t0 = normalise_[0].data();
    const float* t1 = normalise_[1].data();
    const float* t2 = normalise_[2].data();
    const int w = placement_.contentWidth;
    for (int y = 0; y < placement_.contentHeight; ++y) {
        const std::size_t at = static_cast<std::size_t>(y + placement_.top) * static_cast<std::size_t>(input_.width) +
                               static_cast<std::size_t>(placement_.left);
        float* c0 = dst + at;
        float* c1 = dst + plane + at;
        float* c2 = dst + 2 * plane + at;
        const Rgb8* in = resized_.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(w);
        for (int x = 0; x < w; ++x) {
            const Rgb8 p = in[x];
            c0[x] = t0[bgr ? p.b : p.r];
            c1[x] = t1[p.g];
            c2[x] = t2[bgr ? p.r : p.b];
        }
    }
    return {};
}

}  // namespace pickline::segmentation
