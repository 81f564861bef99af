#include "tools/evaluate/segmentation_metrics.hpp"

#include <limits>

namespace pickline {
namespace {
constexpr double kUndefined = std::numeric_limits<double>::quiet_NaN();
std::size_t idx(int i) { return static_cast<std::size_t>(i); }
}  // namespace

std::uint8_t scoredLabel(std::uint8_t label) noexcept {
    return label == kLabelLeaf ? static_cast<std::uint8_t>(kLabelBackground) : label;
}

bool isScoredClass(int label) noexcept {
    return label >= 0 && label < kLabelCount && label != kLabelLeaf;
}

Status SegmentationScorer::add(ConstLabelView truth, ConstLabelView predicted, const char* what) {
    PICKLINE_TRY(checkSize(predicted, truth.width(), truth.height(), what));
    std::array<std::array<std::uint64_t, kLabelCount>, kLabelCount> counts{};
    for (int y = 0; y < truth.height(); ++y) {
        const std::uint8_t* t = truth.row(y);
        const std::uint8_t* p = predicted.row(y);
        for (int x = 0; x < truth.width(); ++x) {
            if (t[x] >= kLabelCount || p[x] >= kLabelCount) {
                return PICKLINE_FAIL(ErrorCode::kFormat,
                                     "%s: pixel (%d, %d) has label %u (truth) / %u (predicted), "
                                     "labels are 0..%d",
                                     what, x, y, t[x], p[x], kLabelCount - 1);
            }
            ++counts[scoredLabel(t[x])][scoredLabel(p[x])];
        }
    }
    for (int i = 0; i < kLabelCount; ++i) {
        for (int j = 0; j < kLabelCount; ++j) sums_.confusion[idx(i)][idx(j)] += counts[idx(i)][idx(j)];
    }
    ++sums_.frames;
    sums_.pixels += truth.pixelCount();
    return {};
}

SegmentationReport SegmentationScorer::report() const {
    SegmentationReport r = sums_;
    double all = 0.0, foreground = 0.0, diagonal = 0.0;
    int allCount = 0, foregroundCount = 0;
    for (int c = 0; c < kLabelCount; ++c) {
        std::uint64_t row = 0, col = 0;
        for (int k = 0; k < kLabelCount; ++k) {
            row += r.confusion[idx(c)][idx(k)];
            col += r.confusion[idx(k)][idx(c)];
        }
        const std::uint64_t hit = r.confusion[idx(c)][idx(c)];
        diagonal += static_cast<double>(hit);
        const std::uint64_t unionPx = row + col - hit;
        if (!isScoredClass(c) || unionPx == 0) {
            r.iou[idx(c)] = kUndefined;
            continue;
        }
        r.iou[idx(c)] = static_cast<double>(hit) / static_cast<double>(unionPx);
        all += r.iou[idx(c)];
        ++allCount;
        if (c != kLabelBackground) {
            foreground += r.iou[idx(c)];
            ++foregroundCount;
        }
    }
    r.miou = allCount > 0 ? all / allCount : kUndefined;
    r.miouForeground = foregroundCount > 0 ? foreground / foregroundCount : kUndefined;
    r.pixelAccuracy = r.pixels > 0 ? diagonal / static_cast<double>(r.pixels) : kUndefined;
    return r;
}

}  // namespace pickline
