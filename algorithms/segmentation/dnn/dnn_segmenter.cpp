#include "algorithms/segmentation/dnn/dnn_segmenter.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <string>
#include <vector>

#include "algorithms/core/labels.hpp"
#include "algorithms/segmentation/dnn/onnx_model.hpp"

namespace pickline::segmentation {

DnnSegmenter::DnnSegmenter(ModelCard card, cv::dnn::Net net, std::string modelPath)
    : card_(std::move(card)), net_(std::move(net)), description_("dnn " + modelPath), input_(card_.input) {
    for (std::size_t c = 0; c < card_.output.labels.size(); ++c) {
        channelLabel_[c] = card_.output.labels[c];
        if (card_.output.decision == DecisionKind::kThreshold) {
            threshold_[c] = static_cast<float>(card_.output.thresholds[c]);
        }
    }
}

Expected<DnnSegmenter> DnnSegmenter::load(const std::string& modelPath) noexcept {
    auto model = loadOnnxModel(modelPath, ModelKind::kSegmentation);
    if (!model) return std::unexpected(model.error());
    try {
        DnnSegmenter seg(std::move(model->card), std::move(model->net), modelPath);
        PICKLINE_TRY(seg.checkOutputShape(modelPath.c_str()));
        return seg;
    } catch (const std::exception& e) {
        return PICKLINE_FAIL(ErrorCode::kInternal, "%s: %s", modelPath.c_str(), e.what());
    }
}

bool DnnSegmenter::outputHasCardShape(const cv::Mat& m) const noexcept {
    const ModelCard::Output& out = card_.output;
    return m.dims == 4 && m.size[0] == 1 && m.size[1] == card_.classCount() && m.size[2] == out.height &&
           m.size[3] == out.width && m.type() == CV_32F;
}

// The output of two passes on a zero input (forwardZeroInput) against the card.
Status DnnSegmenter::checkOutputShape(const char* modelPath) {
    const ModelCard::Output& out = card_.output;
    auto forward = forwardZeroInput(net_, card_.input, modelPath);
    if (!forward) return std::unexpected(forward.error());
    const cv::Mat& result = *forward;
    if (!outputHasCardShape(result)) {
        return PICKLINE_FAIL(ErrorCode::kFormat,
                             "%s: output %s%s does not match its card (%s: output.classes names %d, output.height "
                             "%d, output.width %d: expected [1, %d, %d, %d] float32)",
                             modelPath, shapeText(result).c_str(), result.type() == CV_32F ? "" : " (not float32)",
                             modelCardPath(modelPath).c_str(), card_.classCount(), out.height, out.width,
                             card_.classCount(), out.height, out.width);
    }
    return {};
}

std::string DnnSegmenter::details() const { return describeModelCard(card_, "    "); }

Status DnnSegmenter::configure(int colourWidth, int colourHeight, Arena& arena) {
    colourWidth_ = colourWidth;
    colourHeight_ = colourHeight;
    const ModelCard::Output& out = card_.output;
    PICKLINE_TRY(input_.configure(colourWidth, colourHeight, false, arena));
    auto labels = arena.allocate<std::uint8_t>(
        static_cast<std::size_t>(out.width) * static_cast<std::size_t>(out.height), "dnn.output_labels");
    if (!labels) return std::unexpected(labels.error());
    PICKLINE_TRY(upX_.configure(ResizeKind::kNearest, out.width, colourWidth, arena, "dnn.upscale_columns"));
    PICKLINE_TRY(upY_.configure(ResizeKind::kNearest, out.height, colourHeight, arena, "dnn.upscale_rows"));
    outputLabels_ = *labels;
    return {};
}

Status DnnSegmenter::preprocess(ConstColourView colour) noexcept {
    if (input_.blob().empty()) {
        return PICKLINE_FAIL(ErrorCode::kInternal, "dnn: segment before configure on a real arena");
    }
    return input_.run(colour);
}

Status DnnSegmenter::runNet() noexcept {
    PICKLINE_TRY(forwardPass(net_, input_.blob(), output_, "dnn"));
    if (!outputHasCardShape(output_) || !output_.isContinuous()) {
        return PICKLINE_FAIL(ErrorCode::kInternal, "dnn: forward pass gave an output of another shape than at load");
    }
    return {};
}

Status DnnSegmenter::forward(ConstColourView colour) noexcept {
    PICKLINE_TRY(preprocess(colour));
    return runNet();
}

// Argmax over the channels; the first of equal scores wins.
void DnnSegmenter::labelsAtOutputSize() noexcept {
    const std::size_t plane = outputLabels_.size();
    const int classes = card_.classCount();
    const float* scores = output_.ptr<float>();
    for (std::size_t i = 0; i < plane; ++i) {
        int best = 0;
        float bestScore = scores[i];
        for (int c = 1; c < classes; ++c) {
            const float s = scores[static_cast<std::size_t>(c) * plane + i];
            if (s > bestScore) {
                best = c;
                bestScore = s;
            }
        }
        outputLabels_[i] = channelLabel_[static_cast<std::size_t>(best)];
    }
}

// Softmax per pixel; among the classes whose probability is over their threshold, the most
// probable (the first of equals); background when none is.
void DnnSegmenter::labelsByThreshold() noexcept {
    const std::size_t plane = outputLabels_.size();
    const int classes = card_.classCount();
    const float* scores = output_.ptr<float>();
    for (std::size_t i = 0; i < plane; ++i) {
        float top = scores[i];
        for (int c = 1; c < classes; ++c) top = std::max(top, scores[static_cast<std::size_t>(c) * plane + i]);
        std::array<float, 8> e{};
        float sum = 0.0f;
        for (int c = 0; c < classes; ++c) {
            e[static_cast<std::size_t>(c)] = std::exp(scores[static_cast<std::size_t>(c) * plane + i] - top);
            sum += e[static_cast<std::size_t>(c)];
        }
        std::uint8_t label = kLabelBackground;
        float best = -1.0f;
        for (int c = 0; c < classes; ++c) {
            const float p = e[static_cast<std::size_t>(c)] / sum;
            if (p > threshold_[static_cast<std::size_t>(c)] && p > best) {
                best = p;
                label = channelLabel_[static_cast<std::size_t>(c)];
            }
        }
        outputLabels_[i] = label;
    }
}

Status DnnSegmenter::decide(LabelView labels) noexcept {
    if (labels.width() != colourWidth_ || labels.height() != colourHeight_ || labels.empty()) {
        return PICKLINE_FAIL(ErrorCode::kFormat, "dnn: label map %dx%d, configured for %dx%d", labels.width(),
                             labels.height(), colourWidth_, colourHeight_);
    }
    if (output_.empty()) return PICKLINE_FAIL(ErrorCode::kInternal, "dnn: no forward pass to decide from");
    if (card_.output.decision == DecisionKind::kArgmax) {
        labelsAtOutputSize();
    } else {
        labelsByThreshold();
    }
    const std::size_t outWidth = static_cast<std::size_t>(card_.output.width);
    for (int y = 0; y < colourHeight_; ++y) {
        const std::uint8_t* in =
            outputLabels_.data() + static_cast<std::size_t>(upY_.first[static_cast<std::size_t>(y)]) * outWidth;
        std::uint8_t* row = labels.row(y);
        for (int x = 0; x < colourWidth_; ++x) row[x] = in[upX_.first[static_cast<std::size_t>(x)]];
    }
    return {};
}

Status DnnSegmenter::segment(ConstColourView colour, LabelView labels) noexcept {
    if (colour.width() != labels.width() || colour.height() != labels.height()) {
        return PICKLINE_FAIL(ErrorCode::kFormat, "dnn: colour %dx%d and label map %dx%d differ", colour.width(),
                             colour.height(), labels.width(), labels.height());
    }
    PICKLINE_TRY(forward(colour));
    return decide(labels);
}

}  // namespace pickline::segmentation
