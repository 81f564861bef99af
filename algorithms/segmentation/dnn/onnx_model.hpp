// Loading an ONNX model with its card, shared by the DNN segmenter and the DNN detector: the card
// beside the model (NAME.card.toml), of the kind the caller runs; the model file named by the card;
// its sha256 against the card's; the net read by OpenCV dnn from the bytes just hashed (so the
// file cannot change between the check and the load); OpenCV on one thread, backend OpenCV,
// target CPU. Start-up code: may allocate, never throws (OpenCV's exceptions become errors).
#pragma once

#include <string>

#include <opencv2/dnn.hpp>

#include "algorithms/core/error.hpp"
#include "algorithms/segmentation/dnn/model_card.hpp"

namespace pickline::segmentation {

struct OnnxModel {
    ModelCard card;
    cv::dnn::Net net;
};

Expected<OnnxModel> loadOnnxModel(const std::string& modelPath, ModelKind kind) noexcept;

// "[1, 3, 24, 32]": a blob's shape for messages.
std::string shapeText(const cv::Mat& m);

}  // namespace pickline::segmentation
