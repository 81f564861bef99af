#include "algorithms/detection/yolo_decoder.hpp"

#include <algorithm>
#include <cmath>

namespace pickline::detection {

BoxMapping BoxMapping::fromPlacement(int imageWidth, int imageHeight, int contentWidth, int contentHeight,
                                     int left, int top) noexcept {
    BoxMapping m;
    m.scaleX = static_cast<float>(static_cast<double>(imageWidth) / contentWidth);
    m.scaleY = static_cast<float>(static_cast<double>(imageHeight) / contentHeight);
    m.offsetX = static_cast<float>(left);
    m.offsetY = static_cast<float>(top);
    m.imageWidth = imageWidth;
    m.imageHeight = imageHeight;
    return m;
}

float boxIou(float ax0, float ay0, float ax1, float ay1, float bx0, float by0, float bx1, float by1) noexcept {
    const float iw = std::min(ax1, bx1) - std::max(ax0, bx0);
    const float ih = std::min(ay1, by1) - std::max(ay0, by0);
    const float inter = (iw > 0.0f ? iw : 0.0f) * (ih > 0.0f ? ih : 0.0f);
    const float uni = (ax1 - ax0) * (ay1 - ay0) + (bx1 - bx0) * (by1 - by0) - inter;
    return uni > 0.0f ? inter / uni : 0.0f;
}

Status YoloDecoder::configure(std::size_t rows, int classes, const YoloDecoderParams& params,
                              Arena& arena) noexcept {
    if (rows == 0 || rows > (std::size_t{1} << 20)) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange, "yolo decoder: %zu rows, 1..1048576 allowed", rows);
    }
    if (classes < 1 || classes > kMaxClasses) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange, "yolo decoder: %d classes, 1..%d allowed", classes, kMaxClasses);
    }
    if (!(params.confidence >= 0.0f && params.confidence < 1.0f)) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange, "yolo decoder: confidence %g must be in [0, 1)",
                             static_cast<double>(params.confidence));
    }
    if (!(params.iou > 0.0f && params.iou <= 1.0f)) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange, "yolo decoder: iou %g must be in (0, 1]",
                             static_cast<double>(params.iou));
    }
    if (params.maxDetections == 0) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange, "yolo decoder: maxDetections must be at least 1");
    }
    rows_ = rows;
    classes_ = classes;
    params_ = params;
    auto candidates = arena.allocate<Candidate>(rows, "yolo_decoder.candidates");
    if (!candidates) return std::unexpected(candidates.error());
    candidates_ = *candidates;
    const std::size_t keep = std::min<std::size_t>(rows, params.maxDetections);
    auto kept = arena.allocate<std::uint32_t>(keep, "yolo_decoder.kept");
    if (!kept) return std::unexpected(kept.error());
    kept_ = *kept;
    return {};
}

std::uint32_t YoloDecoder::collect(std::span<const float> output, YoloDecodeStats& stats) noexcept {
    const std::size_t stride = 5 + static_cast<std::size_t>(classes_);
    const float conf = params_.confidence;
    std::uint32_t n = 0;
    for (std::size_t r = 0; r < rows_; ++r) {
        const float* row = output.data() + r * stride;
        const float obj = row[4];
        if (!std::isfinite(obj)) {
            ++stats.nonFinite;
            continue;
        }
        if (!(obj > conf)) continue;
        int best = 0;
        float bestScore = row[5];
        bool finite = std::isfinite(bestScore);
        for (int c = 1; c < classes_; ++c) {
            const float s = row[5 + c];
            finite = finite && std::isfinite(s);
            if (s > bestScore) {
                best = c;
                bestScore = s;
            }
        }
        finite = finite && std::isfinite(row[0]) && std::isfinite(row[1]) && std::isfinite(row[2]) &&
                 std::isfinite(row[3]);
        if (!finite) {
            ++stats.nonFinite;
            continue;
        }
        const float score = obj * bestScore;
        if (!(score > conf)) continue;
        const float hw = 0.5f * row[2];
        const float hh = 0.5f * row[3];
        candidates_[n++] = Candidate{row[0] - hw, row[1] - hh, row[0] + hw, row[1] + hh, score,
                                     static_cast<std::int32_t>(best), static_cast<std::uint32_t>(r)};
    }
    return n;
}

Expected<YoloDecodeStats> YoloDecoder::decode(std::span<const float> output, const BoxMapping& mapping,
                                              FixedVector<Detection>& out) noexcept {
    out.clear();
    const std::size_t expected = rows_ * (5 + static_cast<std::size_t>(classes_));
    if (candidates_.empty()) return PICKLINE_FAIL(ErrorCode::kInternal, "yolo decoder: decode before configure");
    if (output.size() != expected) {
        return PICKLINE_FAIL(ErrorCode::kFormat, "yolo decoder: output of %zu values, configured for %zu rows x %d",
                             output.size(), rows_, 5 + classes_);
    }
    if (mapping.imageWidth <= 0 || mapping.imageHeight <= 0) {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument, "yolo decoder: colour image %dx%d is empty",
                             mapping.imageWidth, mapping.imageHeight);
    }
    YoloDecodeStats stats;
    const std::uint32_t n = collect(output, stats);
    stats.candidates = n;
    std::sort(candidates_.begin(), candidates_.begin() + n, [](const Candidate& a, const Candidate& b) {
        return a.score > b.score || (a.score == b.score && a.row < b.row);
    });
    const std::size_t limit = std::min<std::size_t>(kept_.size(), out.capacity());
    std::size_t kept = 0;
    std::uint32_t i = 0;
    for (; i < n && kept < limit; ++i) {
        const Candidate& c = candidates_[i];
        bool overlaps = false;
        for (std::size_t k = 0; k < kept && !overlaps; ++k) {
            const Candidate& o = candidates_[kept_[k]];
            overlaps = o.classId == c.classId &&
                       boxIou(c.x0, c.y0, c.x1, c.y1, o.x0, o.y0, o.x1, o.y1) > params_.iou;
        }
        if (overlaps) {
            ++stats.suppressed;
            continue;
        }
        kept_[kept++] = i;
    }
    stats.capped = n - i;
    const float w = static_cast<float>(mapping.imageWidth);
    const float h = static_cast<float>(mapping.imageHeight);
    const auto mapX = [&](float x) { return std::clamp((x - mapping.offsetX) * mapping.scaleX, 0.0f, w); };
    const auto mapY = [&](float y) { return std::clamp((y - mapping.offsetY) * mapping.scaleY, 0.0f, h); };
    for (std::size_t k = 0; k < kept; ++k) {
        const Candidate& c = candidates_[kept_[k]];
        out.push_back(Detection{mapX(c.x0), mapY(c.y0), mapX(c.x1), mapY(c.y1), c.score, c.classId});
    }
    stats.kept = static_cast<std::uint32_t>(kept);
    return stats;
}

}  // namespace pickline::detection
