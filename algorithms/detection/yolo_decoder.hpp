// Decoding a YOLOv5-layout detector output into detections, without allocating.
//
// The output is [1, rows, 5 + C] float32, each row (cx, cy, w, h) in network-input pixels, the
// objectness and C class scores (sigmoids applied inside the exported model, as YOLOv5's export
// does). As YOLOv5's non_max_suppression (utils/general.py, multi_label off, agnostic off):
//   1. candidates: rows with objectness > confidence; class = the highest class score (the first of
//      equals); score = objectness x that class score; kept when score > confidence;
//   2. sorted by score, highest first (ties: lower row first, so the order is total);
//   3. greedy per-class NMS: a candidate is dropped when its IoU with a kept box of its class is
//      > iou (boxes as corners cx -/+ w/2, areas w h, as torchvision's nms);
//   4. at most maxDetections kept (YOLOv5's max_det), in score order;
//   5. boxes mapped from the network input to the colour image (BoxMapping) and clipped to it.
// Rows with a non-finite value among those read are skipped and counted.
//
// configure() carves the candidate table (one entry per row); decode() never allocates.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "algorithms/core/arena.hpp"
#include "algorithms/core/error.hpp"
#include "algorithms/core/fixed_vector.hpp"
#include "algorithms/detection/detection.hpp"

namespace pickline::detection {

struct YoloDecoderParams {
    float confidence = 0.25f;          // YOLOv5 detect.py conf_thres; the model card's output.confidence
    float iou = 0.45f;                 // YOLOv5 detect.py iou_thres; the model card's output.iou
    std::uint32_t maxDetections = 300; // YOLOv5 max_det
};

// Network-input pixels to colour-image pixels: x_colour = (x_input - offsetX) * scaleX, the same
// for y, then clipped to [0, imageWidth] x [0, imageHeight].
struct BoxMapping {
    float scaleX = 1.0f;
    float scaleY = 1.0f;
    float offsetX = 0.0f;
    float offsetY = 0.0f;
    int imageWidth = 0;
    int imageHeight = 0;

    // A network input holding the colour image (W x H) resized to contentWidth x contentHeight at
    // (left, top): plain resize is content = input size at (0, 0); letterbox the scaled, padded frame.
    static BoxMapping fromPlacement(int imageWidth, int imageHeight, int contentWidth, int contentHeight,
                                    int left, int top) noexcept;
};

struct YoloDecodeStats {
    std::uint32_t candidates = 0;   // rows over the confidence threshold
    std::uint32_t suppressed = 0;   // candidates dropped by NMS
    std::uint32_t kept = 0;         // detections written
    std::uint32_t capped = 0;       // candidates left out by maxDetections (or a full output list)
    std::uint32_t nonFinite = 0;    // rows skipped for a NaN or infinite value
};

class YoloDecoder {
public:
    static constexpr int kMaxClasses = 1024;

    Status configure(std::size_t rows, int classes, const YoloDecoderParams& params, Arena& arena) noexcept;

    // `output`: rows x (5 + classes) floats, row-major. Detections go to `out` (cleared first), at
    // most min(maxDetections, out.capacity()).
    Expected<YoloDecodeStats> decode(std::span<const float> output, const BoxMapping& mapping,
                                     FixedVector<Detection>& out) noexcept;

    std::size_t rows() const noexcept { return rows_; }
    int classes() const noexcept { return classes_; }
    const YoloDecoderParams& params() const noexcept { return params_; }

private:
    struct Candidate {
        float x0, y0, x1, y1;  // network-input pixels
        float score;
        std::int32_t classId;
        std::uint32_t row;
    };
    std::uint32_t collect(std::span<const float> output, YoloDecodeStats& stats) noexcept;

    std::size_t rows_ = 0;
    int classes_ = 0;
    YoloDecoderParams params_{};
    std::span<Candidate> candidates_;
    std::span<std::uint32_t> kept_;  // candidate indices kept by NMS, in score order
};

// Intersection over union of two boxes given by corners; 0 when the union is empty.
float boxIou(float ax0, float ay0, float ax1, float ay1, float bx0, float by0, float bx1, float by1) noexcept;

}  // namespace pickline::detection
