#include "algorithms/detection/dnn_detector.hpp"

#include <exception>

#include "algorithms/segmentation/dnn/onnx_model.hpp"

namespace pickline::detection {

using segmentation::ModelCard;

DnnDetector::DnnDetector(ModelCard card, cv::dnn::Net net, std::string modelPath)
    : card_(std::move(card)),
      net_(std::move(net)),
      description_("dnn-detector " + modelPath),
      input_(card_.input) {}

Expected<DnnDetector> DnnDetector::load(const std::string& modelPath) noexcept {
    auto model = segmentation::loadOnnxModel(modelPath, segmentation::ModelKind::kDetection);
    if (!model) return std::unexpected(model.error());
    try {
        DnnDetector det(std::move(model->card), std::move(model->net), modelPath);
        PICKLINE_TRY(det.checkOutputShape(modelPath.c_str()));
        return det;
    } catch (const std::exception& e) {
        return PICKLINE_FAIL(ErrorCode::kInternal, "%s: %s", modelPath.c_str(), e.what());
    }
}

bool DnnDetector::outputHasCardShape(const cv::Mat& m) const noexcept {
    return m.dims == 3 && m.size[0] == 1 && m.size[1] == card_.detection.rows &&
           m.size[2] == 5 + card_.classCount() && m.type() == CV_32F;
}

// The output of two passes on a zero input (segmentation::forwardZeroInput) against the card.
Status DnnDetector::checkOutputShape(const char* modelPath) {
    auto forward = segmentation::forwardZeroInput(net_, card_.input, modelPath);
    if (!forward) return std::unexpected(forward.error());
    const cv::Mat& result = *forward;
    if (!outputHasCardShape(result)) {
        return PICKLINE_FAIL(ErrorCode::kFormat,
                             "%s: output %s%s does not match its card (%s: output.rows %d, output.classes names %d: "
                             "expected [1, %d, %d] float32)",
                             modelPath, segmentation::shapeText(result).c_str(),
                             result.type() == CV_32F ? "" : " (not float32)",
                             segmentation::modelCardPath(modelPath).c_str(), card_.detection.rows, card_.classCount(),
                             card_.detection.rows, 5 + card_.classCount());
    }
    return {};
}

std::string DnnDetector::details() const { return segmentation::describeModelCard(card_, "    "); }

Status DnnDetector::configure(int colourWidth, int colourHeight, std::uint32_t maxDetections,
                              Arena& arena) noexcept {
    PICKLINE_TRY(input_.configure(colourWidth, colourHeight, card_.detection.letterbox, arena));
    YoloDecoderParams params;
    params.confidence = static_cast<float>(card_.detection.confidence);
    params.iou = static_cast<float>(card_.detection.iou);
    params.maxDetections = maxDetections;
    PICKLINE_TRY(decoder_.configure(static_cast<std::size_t>(card_.detection.rows), card_.classCount(), params,
                                    arena));
    const segmentation::InputPlacement& p = input_.placement();
    mapping_ = BoxMapping::fromPlacement(colourWidth, colourHeight, p.contentWidth, p.contentHeight, p.left, p.top);
    return {};
}

Status DnnDetector::preprocess(ConstColourView colour) noexcept { return input_.run(colour); }

Status DnnDetector::runNet() noexcept {
    PICKLINE_TRY(segmentation::forwardPass(net_, input_.blob(), output_, "dnn detector"));
    if (!outputHasCardShape(output_) || !output_.isContinuous()) {
        return PICKLINE_FAIL(ErrorCode::kInternal,
                             "dnn detector: forward pass gave an output of another shape than at load");
    }
    return {};
}

Expected<YoloDecodeStats> DnnDetector::decode(FixedVector<Detection>& out) noexcept {
    if (output_.empty()) return PICKLINE_FAIL(ErrorCode::kInternal, "dnn detector: no forward pass to decode");
    const std::span<const float> values(output_.ptr<float>(), output_.total());
    return decoder_.decode(values, mapping_, out);
}

Expected<YoloDecodeStats> DnnDetector::detect(ConstColourView colour, FixedVector<Detection>& out) noexcept {
    out.clear();
    PICKLINE_TRY(preprocess(colour));
    PICKLINE_TRY(runNet());
    return decode(out);
}

}  // namespace pickline::detection
