#include "algorithms/segmentation/dnn/dnn_segmenter.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <fstream>
#include <string>
#include <vector>

#include "algorithms/core/labels.hpp"
#include "algorithms/core/sha256.hpp"

namespace pickline::segmentation {

namespace {

// A model is some MB; anything beyond this is not one of ours.
constexpr std::size_t kMaxModelBytes = std::size_t{512} << 20;

Expected<std::vector<char>> readModelFile(const std::string& path) {
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    if (!in) {
        return PICKLINE_FAIL(ErrorCode::kNotFound, "%s: cannot open the model file (pipeline.model_path)",
                             path.c_str());
    }
    const std::streamoff size = in.tellg();
    if (size < 0 || static_cast<std::size_t>(size) > kMaxModelBytes) {
        return PICKLINE_FAIL(ErrorCode::kFormat, "%s: cannot take its size, or above %zu MiB", path.c_str(),
                             kMaxModelBytes >> 20);
    }
    std::vector<char> bytes(static_cast<std::size_t>(size));
    in.seekg(0);
    in.read(bytes.data(), size);
    if (!in) return PICKLINE_FAIL(ErrorCode::kIo, "%s: read failed", path.c_str());
    return bytes;
}

std::string shapeText(const cv::Mat& m) {
    std::string out = "[";
    for (int d = 0; d < m.dims; ++d) out += (d == 0 ? "" : ", ") + std::to_string(m.size[d]);
    return out + "]";
}

std::string_view fileName(std::string_view path) noexcept { return path.substr(folderOf(path).size()); }

}  // namespace

DnnSegmenter::DnnSegmenter(ModelCard card, cv::dnn::Net net, std::string modelPath)
    : card_(std::move(card)), net_(std::move(net)), description_("dnn " + modelPath) {
    const ModelCard::Input& in = card_.input;
    for (int c = 0; c < 3; ++c) {
        const auto k = static_cast<std::size_t>(c);
        const auto scale = static_cast<float>(in.scale);
        const auto mean = static_cast<float>(in.mean[k]);
        const auto sd = static_cast<float>(in.stdDev[k]);
        for (int v = 0; v < 256; ++v) {
            // In float32, step by step, as the training tools do it (numpy float32 in
            // tools/segtrain), so that the network sees the very input it was checked on.
            normalise_[k][static_cast<std::size_t>(v)] = (static_cast<float>(v) * scale - mean) / sd;
        }
    }
    for (std::size_t c = 0; c < card_.output.labels.size(); ++c) {
        channelLabel_[c] = card_.output.labels[c];
        if (card_.output.decision == DecisionKind::kThreshold) {
            threshold_[c] = static_cast<float>(card_.output.thresholds[c]);
        }
    }
}

Expected<DnnSegmenter> DnnSegmenter::load(const std::string& modelPath) noexcept {
    try {
        const std::string cardPath = modelCardPath(modelPath);
        auto card = readModelCard(cardPath);
        if (!card) return std::unexpected(card.error());
        if (fileName(modelPath) != card->model) {
            return PICKLINE_FAIL(ErrorCode::kFormat, "%s: model: names \"%s\", but the model is %s", cardPath.c_str(),
                                 card->model.c_str(), modelPath.c_str());
        }
        auto bytes = readModelFile(modelPath);
        if (!bytes) return std::unexpected(bytes.error());
        Sha256 hash;
        hash.update(std::string_view(bytes->data(), bytes->size()));
        const Sha256::Hex hex = Sha256::toHex(hash.finish());
        if (card->sha256 != hex.data()) {
            return PICKLINE_FAIL(ErrorCode::kFormat,
                                 "%s: sha256 %.16s... does not match the card (%s: sha256 %.16s...): the model "
                                 "file is corrupt or not the one the card describes",
                                 modelPath.c_str(), hex.data(), cardPath.c_str(), card->sha256.c_str());
        }
        // From the bytes just hashed, so that the file cannot change between the check and the load.
        cv::dnn::Net net = cv::dnn::readNetFromONNX(bytes->data(), bytes->size());
        if (net.empty()) {
            return PICKLINE_FAIL(ErrorCode::kFormat, "%s: OpenCV dnn read no layers from the model", modelPath.c_str());
        }
        // One core, as every stage of the frame loop (DESIGN.md, data flow): OpenCV's parallel_for_
        // would otherwise spread the layers over worker threads that compete with capture.
        cv::setNumThreads(1);
        net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
        net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
        DnnSegmenter seg(std::move(*card), std::move(net), modelPath);
        PICKLINE_TRY(seg.checkOutputShape(modelPath.c_str()));
        return seg;
    } catch (const cv::Exception& e) {
        return PICKLINE_FAIL(ErrorCode::kFormat, "%s: not loadable by OpenCV dnn: %s", modelPath.c_str(),
                             e.err.c_str());
    } catch (const std::exception& e) {
        return PICKLINE_FAIL(ErrorCode::kInternal, "%s: %s", modelPath.c_str(), e.what());
    }
}

// Two passes on a zero input of the card's size: the shape check, and dnn's own buffers made
// before the first frame (the second pass runs on the blobs the first allocated).
Status DnnSegmenter::checkOutputShape(const char* modelPath) {
    const ModelCard::Input& in = card_.input;
    const ModelCard::Output& out = card_.output;
    const int inputShape[4] = {1, 3, in.height, in.width};
    const cv::Mat zero(4, inputShape, CV_32F, cv::Scalar(0.0));
    cv::Mat result;
    try {
        for (int pass = 0; pass < 2; ++pass) {
            net_.setInput(zero);
            result = net_.forward();
        }
    } catch (const cv::Exception& e) {
        return PICKLINE_FAIL(ErrorCode::kFormat, "%s: the forward pass on the card's input [1, 3, %d, %d] failed: %s",
                             modelPath, in.height, in.width, e.err.c_str());
    }
    const bool ok = result.dims == 4 && result.size[0] == 1 && result.size[1] == card_.classCount() &&
                    result.size[2] == out.height && result.size[3] == out.width && result.type() == CV_32F;
    if (!ok) {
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
    if (colourWidth <= 0 || colourHeight <= 0) {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument, "dnn: colour size %dx%d is empty", colourWidth,
                             colourHeight);
    }
    colourWidth_ = colourWidth;
    colourHeight_ = colourHeight;
    const ModelCard::Input& in = card_.input;
    const ModelCard::Output& out = card_.output;
    const std::size_t inPixels = static_cast<std::size_t>(in.width) * static_cast<std::size_t>(in.height);
    PICKLINE_TRY(resampler_.configure(in.resize, colourWidth, colourHeight, in.width, in.height, arena));
    auto resized = arena.allocate<Rgb8>(inPixels, "dnn.resized");
    if (!resized) return std::unexpected(resized.error());
    auto blob = arena.allocate<float>(3 * inPixels, "dnn.input_blob");
    if (!blob) return std::unexpected(blob.error());
    auto labels = arena.allocate<std::uint8_t>(
        static_cast<std::size_t>(out.width) * static_cast<std::size_t>(out.height), "dnn.output_labels");
    if (!labels) return std::unexpected(labels.error());
    PICKLINE_TRY(upX_.configure(ResizeKind::kNearest, out.width, colourWidth, arena, "dnn.upscale_columns"));
    PICKLINE_TRY(upY_.configure(ResizeKind::kNearest, out.height, colourHeight, arena, "dnn.upscale_rows"));
    resized_ = *resized;
    outputLabels_ = *labels;
    blob_ = cv::Mat();
    if (!arena.isSizing()) {
        const int shape[4] = {1, 3, in.height, in.width};
        blob_ = cv::Mat(4, shape, CV_32F, blob->data());
    }
    return {};
}

Status DnnSegmenter::preprocess(ConstColourView colour) noexcept {
    if (blob_.empty()) return PICKLINE_FAIL(ErrorCode::kInternal, "dnn: segment before configure on a real arena");
    PICKLINE_TRY(resampler_.run(colour, resized_));
    const std::size_t plane = resized_.size();
    float* dst = blob_.ptr<float>();
    const bool bgr = card_.input.channelOrder == ChannelOrder::kBgr;
    // Network channel c takes R, G, B (rgb) or B, G, R (bgr); the tables are in network order.
    float* c0 = dst;
    float* c1 = dst + plane;
    float* c2 = dst + 2 * plane;
    const float* t0 = normalise_[0].data();
    const float* t1 = normalise_[1].data();
    const float* t2 = normalise_[2].data();
    for (std::size_t i = 0; i < plane; ++i) {
        const Rgb8 p = resized_[i];
        c0[i] = t0[bgr ? p.b : p.r];
        c1[i] = t1[p.g];
        c2[i] = t2[bgr ? p.r : p.b];
    }
    return {};
}

Status DnnSegmenter::runNet() noexcept {
    try {
        net_.setInput(blob_);
        net_.forward(output_);
    } catch (const cv::Exception& e) {
        return PICKLINE_FAIL(ErrorCode::kInternal, "dnn: forward pass failed: %s", e.what());
    } catch (const std::exception& e) {
        return PICKLINE_FAIL(ErrorCode::kInternal, "dnn: forward pass failed: %s", e.what());
    }
    const ModelCard::Output& out = card_.output;
    const bool ok = output_.dims == 4 && output_.size[0] == 1 && output_.size[1] == card_.classCount() &&
                    output_.size[2] == out.height && output_.size[3] == out.width && output_.type() == CV_32F &&
                    output_.isContinuous();
    if (!ok) {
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
