// The DNN segmenter: an ONNX model run by OpenCV dnn (backend OpenCV, target CPU), its contract
// read from the model card beside it (model_card.hpp, docs/models.md).
//
// load() does everything that can fail slowly, at start-up: reads and checks the card (kind =
// "segmentation"), checks the model file's sha256 against it, reads the net (onnx_model.hpp, shared
// with the detector) and runs one forward
// pass on a zero input of the card's input size, refusing an output whose shape is not
// [1, classes, output.height, output.width]. That pass also lets dnn allocate its own blobs, so
// that later frames reuse them. load() sets OpenCV to one thread (cv::setNumThreads(1), a
// process-wide setting): the net runs on the frame loop's core like every other stage.
//
// configure() carves the per-frame buffers from the arena: the network input (net_input.hpp: the
// resized colour frame with its resampling tables, the NCHW float blob wrapped once in a cv::Mat
// header that owns nothing, the 256-entry normalisation table per channel), the label map at
// output size and the nearest-neighbour tables back to the colour size.
//
// segment(): resize into the resized buffer (area / linear / nearest, as the card says), channel
// order, scale, mean and std through the tables into the blob, setInput + forward (the output
// blob is the net's own, allocated by the warm-up passes of load(); forward() hands back a header
// to it), then argmax (or the per-class thresholds on softmax probabilities) into the label map
// at output size, and nearest upscaling to the colour size. It never throws: a cv::Exception
// becomes an error. It allocates nothing outside OpenCV dnn's setInput and forward, which do
// allocate on every call (shape vectors, Mat headers of four dimensions and per-layer
// bookkeeping inside OpenCV): the figure is measured and printed by
// tests/algorithms/segmentation/dnn/dnn_segmenter_test.cpp
// (DnnSegmenter.AllocatesNothingOutsideTheForwardPass) and quoted in docs/models.md.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/dnn.hpp>

#include "algorithms/segmentation/dnn/colour_resampler.hpp"
#include "algorithms/segmentation/dnn/model_card.hpp"
#include "algorithms/segmentation/dnn/net_input.hpp"
#include "algorithms/segmentation/segmenter.hpp"

namespace pickline::segmentation {

class DnnSegmenter final : public Segmenter {
public:
    // Start-up: reads `modelPath` (an .onnx) and the card beside it (modelCardPath), with every
    // check of the header comment; each error names the file and, for the card, the key.
    static Expected<DnnSegmenter> load(const std::string& modelPath) noexcept;

    DnnSegmenter(DnnSegmenter&&) noexcept = default;
    DnnSegmenter& operator=(DnnSegmenter&&) noexcept = default;

    const char* description() const noexcept override { return description_.c_str(); }
    // The card's summary, for start-up output.
    std::string details() const override;
    Status configure(int colourWidth, int colourHeight, Arena& arena) override;
    Status segment(ConstColourView colour, LabelView labels) noexcept override;

    // The first half of segment(): preprocessing and the forward pass. Afterwards logits() is the
    // output blob [1, C, H, W] (float32, the net's own memory, valid until the next call).
    Status forward(ConstColourView colour) noexcept;
    const cv::Mat& logits() const noexcept { return output_; }
    // The NCHW input blob of the last forward(), [1, 3, input.height, input.width].
    const cv::Mat& inputBlob() const noexcept { return input_.blob(); }

    // The two halves of the per-frame path apart (for the allocation test and benchmarks):
    // preprocess() fills the blob from a colour frame; runNet() is setInput + forward;
    // decide() turns logits() into `labels` at colour size.
    Status preprocess(ConstColourView colour) noexcept;
    Status runNet() noexcept;
    Status decide(LabelView labels) noexcept;

    const ModelCard& card() const noexcept { return card_; }

private:
    DnnSegmenter(ModelCard card, cv::dnn::Net net, std::string modelPath);
    Status checkOutputShape(const char* modelPath);
    bool outputHasCardShape(const cv::Mat& m) const noexcept;
    void labelsAtOutputSize() noexcept;
    void labelsByThreshold() noexcept;

    ModelCard card_;
    cv::dnn::Net net_;
    std::string description_;
    std::array<std::uint8_t, 8> channelLabel_{};          // output channel -> labels.hpp class
    std::array<float, 8> threshold_{};                    // per output channel (threshold decision)
    int colourWidth_ = 0;
    int colourHeight_ = 0;
    NetInput input_;  // resize and normalisation into the NCHW blob (net_input.hpp)
    cv::Mat output_;           // [1, C, output.height, output.width] CV_32F (the net's)
    std::span<std::uint8_t> outputLabels_;  // output.width x output.height (arena)
    ResampleAxis upX_;  // colour column -> output column (nearest)
    ResampleAxis upY_;  // colour row -> output row (nearest)
};

}  // namespace pickline::segmentation
