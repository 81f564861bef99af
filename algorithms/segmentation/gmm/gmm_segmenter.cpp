#include "algorithms/segmentation/gmm/gmm_segmenter.hpp"

#include <cstdio>

#include "algorithms/core/labels.hpp"

namespace pickline::segmentation {

GmmSegmenter::GmmSegmenter(const GmmModel& model, const GmmSegmenterParams& params) noexcept
    : model_(model), threshold_(params.posteriorThreshold), bits_(params.lutBits) {
    std::snprintf(description_.data(), description_.size(), "gmm %s (p >= %.2f, %d-bit table)",
                  model_.crop.data(), threshold_, bits_);
}

Expected<GmmSegmenter> GmmSegmenter::create(const GmmModel& model, const GmmSegmenterParams& params) noexcept {
    if (!(params.posteriorThreshold > 0.0 && params.posteriorThreshold < 1.0)) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange, "gmm: posterior threshold %g must be in (0, 1)",
                             params.posteriorThreshold);
    }
    if (params.lutBits < 4 || params.lutBits > 8) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange, "gmm: lookup table bits %d must be 4..8", params.lutBits);
    }
    return GmmSegmenter(model, params);
}

std::uint8_t GmmSegmenter::classifyExact(Rgb8 c) const noexcept {
    const double p = model_.posteriorForeground(c.r, c.g, c.b);
    return p >= threshold_ ? kLabelFruit : kLabelBackground;
}

void GmmSegmenter::fillTable() noexcept {
    const int levels = 1 << bits_;
    const double step = static_cast<double>(1 << (8 - bits_));
    const double half = (step - 1.0) / 2.0;  // centre of the bin's integer levels
    std::size_t i = 0;
    for (int r = 0; r < levels; ++r) {
        for (int g = 0; g < levels; ++g) {
            for (int b = 0; b < levels; ++b) {
                const double p = model_.posteriorForeground(r * step + half, g * step + half, b * step + half);
                lut_[i++] = p >= threshold_ ? kLabelFruit : kLabelBackground;
            }
        }
    }
}

Status GmmSegmenter::configure(int colourWidth, int colourHeight, Arena& arena) {
    if (colourWidth <= 0 || colourHeight <= 0) {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument, "gmm: colour size %dx%d is empty", colourWidth,
                             colourHeight);
    }
    width_ = colourWidth;
    height_ = colourHeight;
    auto lut = arena.allocate<std::uint8_t>(std::size_t{1} << (3 * bits_), "gmm.lookup_table");
    if (!lut) return std::unexpected(lut.error());
    lut_ = *lut;
    if (!arena.isSizing()) fillTable();
    return {};
}

Status GmmSegmenter::segment(ConstColourView colour, LabelView labels) noexcept {
    if (colour.width() != labels.width() || colour.height() != labels.height() || colour.empty()) {
        return PICKLINE_FAIL(ErrorCode::kFormat, "gmm: colour %dx%d and label map %dx%d differ",
                             colour.width(), colour.height(), labels.width(), labels.height());
    }
    if (colour.width() > width_ || colour.height() > height_) {
        return PICKLINE_FAIL(ErrorCode::kFormat, "gmm: colour frame %dx%d is larger than configured %dx%d",
                             colour.width(), colour.height(), width_, height_);
    }
    const std::uint8_t* lut = lut_.data();
    for (int y = 0; y < colour.height(); ++y) {
        const Rgb8* in = colour.row(y);
        std::uint8_t* out = labels.row(y);
        for (int x = 0; x < colour.width(); ++x) out[x] = lut[index(in[x])];
    }
    return {};
}

}  // namespace pickline::segmentation
