// The model card: the contract of an ONNX model, in NAME.card.toml beside NAME.onnx
// (docs/models.md). Two kinds share the format and its [input] section:
//   kind = "segmentation"  [output] layout "nchw": output size, class names in channel order (labels
//                          of labels.hpp) and how scores become labels (argmax or thresholds);
//   kind = "detection"     [output] layout "yolov5": rows [1, rows, 5 + classes] of (cx, cy, w, h,
//                          objectness, class scores), class names, letterbox or plain resize, and
//                          the confidence and IoU thresholds of the decoder.
// It says what the network expects (input size, channel order, scaling, mean/std, resize) and what
// it gives. parseModelCard checks everything the text alone can prove; DnnSegmenter and
// DnnDetector check the rest against the model (sha256, shape), and each refuses the other's kind.
// Start-up code: may allocate, never throws.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "algorithms/core/error.hpp"

namespace pickline::segmentation {

enum class ChannelOrder : std::uint8_t { kRgb, kBgr };
enum class ResizeKind : std::uint8_t { kArea, kLinear, kNearest };
enum class DecisionKind : std::uint8_t { kArgmax, kThreshold };
enum class ModelKind : std::uint8_t { kSegmentation, kDetection };

struct ModelCard {
    static constexpr int kVersion = 1;
    static constexpr int kMaxSide = 4096;     // px, input or output
    static constexpr std::size_t kMaxBytes = 64 * 1024;
    static constexpr int kMaxRows = 1 << 20;            // detection rows (YOLOv5 at 1280: 102000)
    static constexpr int kMaxDetectionClasses = 1024;

    ModelKind kind = ModelKind::kSegmentation;
    std::string model;   // file name of the model, beside the card (no folder)
    std::string sha256;  // 64 lower-case hex digits

    struct Input {
        int width = 0;
        int height = 0;
        ChannelOrder channelOrder = ChannelOrder::kRgb;
        double scale = 1.0;                  // pixel (0..255) * scale, then
        std::array<double, 3> mean{};        // (v - mean[c]) / stdDev[c], c in channel order
        std::array<double, 3> stdDev{1.0, 1.0, 1.0};
        ResizeKind resize = ResizeKind::kArea;
    } input;

    struct Output {  // kind = "segmentation"
        int width = 0;
        int height = 0;
        std::vector<std::uint8_t> labels;  // labels.hpp class of each output channel
        DecisionKind decision = DecisionKind::kArgmax;
        std::vector<double> thresholds;    // per channel, on softmax probabilities (threshold only)
    } output;

    struct Detection {  // kind = "detection": its [output] section
        std::vector<std::string> classes;  // names in class-score column order
        int rows = 0;                      // candidate rows of the output [1, rows, 5 + classes]
        bool letterbox = false;            // aspect kept, padded (YOLOv5's letterbox); else plain resize
        double confidence = 0.25;          // objectness x class score must exceed it, in [0, 1)
        double iou = 0.45;                 // NMS: a box overlapping a kept one by more is dropped, (0, 1]
    } detection;

    struct Provenance {  // optional, informational
        std::string trainedOn;
        std::string command;
        bool hasSeed = false;
        std::int64_t seed = 0;
    } provenance;

    int classCount() const noexcept {
        return static_cast<int>(kind == ModelKind::kSegmentation ? output.labels.size() : detection.classes.size());
    }
};

// Parses and checks a card's text; errors name `sourceName`, the line and the key
// ("m.card.toml:12: output.classes: unknown class 'stem'; known: background, fruit, ...").
Expected<ModelCard> parseModelCard(std::string_view text, const char* sourceName);

// "models/seg/demo-seg.card.toml" for "models/seg/demo-seg.onnx" (the extension, if any, replaced).
std::string modelCardPath(std::string_view modelPath);

// The folder part of a path, with its trailing '/' ("" for a bare file name).
std::string_view folderOf(std::string_view path) noexcept;

// Reads and parses the card at `cardPath`; a missing or unreadable file is an error naming it.
Expected<ModelCard> readModelCard(const std::string& cardPath);

// Lines for start-up output (pickline --check), each starting with `indent`.
std::string describeModelCard(const ModelCard& card, const char* indent);

const char* channelOrderName(ChannelOrder order) noexcept;
const char* resizeName(ResizeKind kind) noexcept;
const char* decisionName(DecisionKind kind) noexcept;
const char* modelKindName(ModelKind kind) noexcept;

// A card of another kind than `expected` (a detector card given to the segmenter, say): the error.
Status requireKind(const ModelCard& card, ModelKind expected, const char* cardPath);

}  // namespace pickline::segmentation
