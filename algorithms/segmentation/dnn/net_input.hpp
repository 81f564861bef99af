// The input side of an ONNX model run by OpenCV dnn, shared by the DNN segmenter and the DNN
// detector: the colour frame resized to the card's input size (colour_resampler.hpp), optionally
// letterboxed, then channel order, scale, mean and std through a 256-entry table per channel into
// an NCHW float blob over arena memory (wrapped once in a cv::Mat header that owns nothing).
//
// Placement (placeInput): plain resize stretches the frame over the whole input; letterbox keeps
// its aspect as YOLOv5's letterbox() does (utils/augmentations.py, auto = False, scaleup = True):
// r = min(inW / W, inH / H), content round(W r) x round(H r) (round half to even, as Python's
// round), placed at left = floor((inW - contentW) / 2), top = floor((inH - contentH) / 2), the
// border filled with grey level kLetterboxPad before normalisation.
//
// configure() carves every buffer; run() never allocates.
#pragma once

#include <array>
#include <span>

#include <opencv2/core.hpp>

#include "algorithms/core/arena.hpp"
#include "algorithms/core/error.hpp"
#include "algorithms/core/image_view.hpp"
#include "algorithms/segmentation/dnn/colour_resampler.hpp"
#include "algorithms/segmentation/dnn/model_card.hpp"

namespace pickline::segmentation {

// YOLOv5's letterbox border, color=(114, 114, 114).
inline constexpr std::uint8_t kLetterboxPad = 114;

// Where the colour frame lands in the network input, in input pixels.
struct InputPlacement {
    int contentWidth = 0;   // the resized frame
    int contentHeight = 0;
    int left = 0;           // its top-left corner in the input
    int top = 0;
};

InputPlacement placeInput(int colourWidth, int colourHeight, int inputWidth, int inputHeight,
                          bool letterbox) noexcept;

class NetInput {
public:
    // Normalisation tables from the card's input section.
    explicit NetInput(const ModelCard::Input& input) noexcept;

    Status configure(int colourWidth, int colourHeight, bool letterbox, Arena& arena) noexcept;
    // Fills blob() from a frame of the configured size.
    Status run(ConstColourView colour) noexcept;

    // [1, 3, input.height, input.width] CV_32F over arena memory; empty on a sizing arena.
    const cv::Mat& blob() const noexcept { return blob_; }
    const InputPlacement& placement() const noexcept { return placement_; }

private:
    void fillPadding() noexcept;

    ModelCard::Input input_;
    std::array<std::array<float, 256>, 3> normalise_{};  // [network channel][pixel value]
    InputPlacement placement_;
    bool letterbox_ = false;
    ColourResampler resampler_;
    std::span<Rgb8> resized_;  // contentWidth x contentHeight (arena)
    cv::Mat blob_;
};

}  // namespace pickline::segmentation
