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

// Two forward passes on a zero input of the card's input size [1, 3, height, width]: the output
// for the caller's shape check, and dnn's own buffers made before the first frame (the second pass
// runs on the blobs the first allocated). A failing pass (an OpenCV exception) is an error naming
// the model; other exceptions (out of memory) reach the caller's load().
Expected<cv::Mat> forwardZeroInput(cv::dnn::Net& net, const ModelCard::Input& input, const char* modelPath);

// The per-frame forward pass: `blob` in, the net's output into `output` (its buffer reused from
// frame to frame). An exception from OpenCV is an error "WHO: forward pass failed: ...".
Status forwardPass(cv::dnn::Net& net, const cv::Mat& blob, cv::Mat& output, const char* who) noexcept;

// "[1, 3, 24, 32]": a blob's shape for messages.
std::string shapeText(const cv::Mat& m);

}  // namespace pickline::segmentation
