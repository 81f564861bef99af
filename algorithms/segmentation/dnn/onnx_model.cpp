#include "algorithms/segmentation/dnn/onnx_model.hpp"

#include <exception>
#include <fstream>
#include <string_view>
#include <vector>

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

std::string_view fileName(std::string_view path) noexcept { return path.substr(folderOf(path).size()); }

Expected<OnnxModel> load(const std::string& modelPath, ModelKind kind) {
    const std::string cardPath = modelCardPath(modelPath);
    auto card = readModelCard(cardPath);
    if (!card) return std::unexpected(card.error());
    PICKLINE_TRY(requireKind(*card, kind, cardPath.c_str()));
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
    cv::dnn::Net net = cv::dnn::readNetFromONNX(bytes->data(), bytes->size());
    if (net.empty()) {
        return PICKLINE_FAIL(ErrorCode::kFormat, "%s: OpenCV dnn read no layers from the model", modelPath.c_str());
    }
    // One core, as every stage of the frame loop (DESIGN.md, data flow): OpenCV's parallel_for_
    // would otherwise spread the layers over worker threads that compete with capture.
    cv::setNumThreads(1);
    net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
    net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
    return OnnxModel{std::move(*card), std::move(net)};
}

}  // namespace

Expected<OnnxModel> loadOnnxModel(const std::string& modelPath, ModelKind kind) noexcept {
    try {
        return load(modelPath, kind);
    } catch (const cv::Exception& e) {
        return PICKLINE_FAIL(ErrorCode::kFormat, "%s: not loadable by OpenCV dnn: %s", modelPath.c_str(),
                             e.err.c_str());
    } catch (const std::exception& e) {
        return PICKLINE_FAIL(ErrorCode::kInternal, "%s: %s", modelPath.c_str(), e.what());
    }
}

Expected<cv::Mat> forwardZeroInput(cv::dnn::Net& net, const ModelCard::Input& in, const char* modelPath) {
    try {
        const int inputShape[4] = {1, 3, in.height, in.width};
        const cv::Mat zero(4, inputShape, CV_32F, cv::Scalar(0.0));
        cv::Mat result;
        for (int pass = 0; pass < 2; ++pass) {
            net.setInput(zero);
            result = net.forward();
        }
        return result;
    } catch (const cv::Exception& e) {
        return PICKLINE_FAIL(ErrorCode::kFormat, "%s: the forward pass on the card's input [1, 3, %d, %d] failed: %s",
                             modelPath, in.height, in.width, e.err.c_str());
    }
}

Status forwardPass(cv::dnn::Net& net, const cv::Mat& blob, cv::Mat& output, const char* who) noexcept {
    try {
        net.setInput(blob);
        net.forward(output);
    } catch (const std::exception& e) {  // cv::Exception among them
        return PICKLINE_FAIL(ErrorCode::kInternal, "%s: forward pass failed: %s", who, e.what());
    }
    return {};
}

std::string shapeText(const cv::Mat& m) {
    std::string out = "[";
    for (int d = 0; d < m.dims; ++d) out += (d == 0 ? "" : ", ") + std::to_string(m.size[d]);
    return out + "]";
}

}  // namespace pickline::segmentation
