// The DNN detector: a YOLOv5-layout ONNX model run by OpenCV dnn (backend OpenCV, target CPU), its
// contract read from the model card beside it (kind = "detection", docs/models.md), so that a
// user's own YOLOv5 export drops in with a card of its own.
//
// load(), at start-up: the card and the model through onnx_model.hpp (the segmenter's loader: card
// kind, file name, sha256, OpenCV on one thread), then two forward passes on a zero input of the
// card's size, refusing an output that is not [1, output.rows, 5 + classes] float32; the passes
// also let dnn allocate its own blobs before the first frame.
//
// configure(): the network input (net_input.hpp: resize, letterbox when the card says so,
// normalisation, the NCHW blob over arena memory), the decoder's candidate table
// (yolo_decoder.hpp) and the mapping of boxes back to the colour image.
//
// detect(): preprocess, setInput + forward, decode into the caller's list. It never throws: a
// cv::Exception becomes an error. It allocates nothing outside OpenCV dnn's setInput and forward,
// which allocate on every call (shape vectors, Mat headers, per-layer bookkeeping); the count is
// measured and printed by tests/algorithms/detection/dnn_detector_test.cpp
// (DnnDetector.AllocatesNothingOutsideTheForwardPass).
#pragma once

#include <cstdint>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/dnn.hpp>

#include "algorithms/core/arena.hpp"
#include "algorithms/core/error.hpp"
#include "algorithms/core/fixed_vector.hpp"
#include "algorithms/core/image_view.hpp"
#include "algorithms/detection/detection.hpp"
#include "algorithms/detection/yolo_decoder.hpp"
#include "algorithms/segmentation/dnn/model_card.hpp"
#include "algorithms/segmentation/dnn/net_input.hpp"

namespace pickline::detection {

class DnnDetector {
public:
    static Expected<DnnDetector> load(const std::string& modelPath) noexcept;

    DnnDetector(DnnDetector&&) noexcept = default;
    DnnDetector& operator=(DnnDetector&&) noexcept = default;

    // "dnn-detector models/det/demo-det.onnx", and the card's summary for start-up output.
    const char* description() const noexcept { return description_.c_str(); }
    std::string details() const;

    // Frames of colourWidth x colourHeight; at most maxDetections per frame (also capped by the
    // decoder's YOLOv5 default and by the caller's list).
    Status configure(int colourWidth, int colourHeight, std::uint32_t maxDetections, Arena& arena) noexcept;

    Expected<YoloDecodeStats> detect(ConstColourView colour, FixedVector<Detection>& out) noexcept;

    // The parts of detect() apart (allocation test, benchmarks).
    Status preprocess(ConstColourView colour) noexcept;
    Status runNet() noexcept;
    Expected<YoloDecodeStats> decode(FixedVector<Detection>& out) noexcept;

    const segmentation::ModelCard& card() const noexcept { return card_; }
    // The last forward pass's output [1, rows, 5 + C] (the net's memory).
    const cv::Mat& output() const noexcept { return output_; }
    const cv::Mat& inputBlob() const noexcept { return input_.blob(); }
    const BoxMapping& mapping() const noexcept { return mapping_; }

private:
    DnnDetector(segmentation::ModelCard card, cv::dnn::Net net, std::string modelPath);
    Status checkOutputShape(const char* modelPath);
    bool outputHasCardShape(const cv::Mat& m) const noexcept;

    segmentation::ModelCard card_;
    cv::dnn::Net net_;
    std::string description_;
    segmentation::NetInput input_;
    YoloDecoder decoder_;
    BoxMapping mapping_;
    cv::Mat output_;
};

}  // namespace pickline::detection
