#include "algorithms/pipelines/stem_close/stem_mask.hpp"

#include <cmath>

namespace pickline::pipelines {

namespace {

// First row of the fork box that holds a fork pixel (the box of a model's mask need not be tight).
int topRow(const segmentation::InstanceMask& fork) noexcept {
    for (int y = 0; y < fork.mask.height(); ++y) {
        const std::uint16_t* row = fork.mask.row(y);
        for (int x = 0; x < fork.mask.width(); ++x) {
            if (row[x] == fork.value) return fork.y0 + y;
        }
    }
    return fork.y0 + fork.mask.height();
}

}  // namespace

Status StemMask::configure(const StemMaskParams& params, int maxWidth, int maxHeight,
                           Arena& arena) noexcept {
    if (params.minPixels < 1) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange, "stem mask: minPixels must be at least 1");
    }
    PICKLINE_TRY(pieces_.configure({params.maxPieces, 1}, maxWidth, maxHeight, arena));
    auto storage = arena.allocate<std::uint8_t>(
        static_cast<std::size_t>(maxWidth) * static_cast<std::size_t>(maxHeight), "stem_mask.mask");
    if (!storage) return std::unexpected(storage.error());
    storage_ = *storage;
    params_ = params;
    maxWidth_ = maxWidth;
    maxHeight_ = maxHeight;
    return {};
}

Expected<StemMaskStats> StemMask::process(const segmentation::InstanceMask& bunch,
                                          const segmentation::InstanceMask& fork) noexcept {
    if (storage_.empty())
        return PICKLINE_FAIL(ErrorCode::kInternal, "stem mask: process before configure");
    StemMaskStats stats;
    stats.cutRow = topRow(fork);
    x0_ = bunch.x0;
    y0_ = bunch.y0;
    const int w = bunch.mask.width();
    const int h = stats.cutRow - bunch.y0;
    if (w > maxWidth_ || bunch.mask.height() > maxHeight_) {
        return PICKLINE_FAIL(ErrorCode::kFormat,
                             "stem mask: bunch box %dx%d is larger than the configured %dx%d", w,
                             bunch.mask.height(), maxWidth_, maxHeight_);
    }
    if (h <= 0 || w <= 0) {
        mask_ = LabelView::packed(storage_.data(), 1, 1);
        storage_[0] = 0;
        return stats;
    }
    const int rows = h < bunch.mask.height() ? h : bunch.mask.height();
    mask_ = LabelView::packed(storage_.data(), w, rows);
    for (int y = 0; y < rows; ++y) {
        const std::uint16_t* in = bunch.mask.row(y);
        std::uint8_t* out = mask_.row(y);
        for (int x = 0; x < w; ++x) {
            out[x] = in[x] == bunch.value ? 1 : 0;
            stats.abovePixels += out[x];
        }
    }
    auto cc = pieces_.process(mask_, morphology::LabelSet::nonZero());
    if (!cc) return std::unexpected(cc.error());
    const auto pieces = pieces_.components();
    stats.pieces = cc->components + cc->droppedOverflow;
    // The piece that meets the fork: on the row just above the fork's top, the piece pixel nearest
    // the fork's centre column (a bunch instance merged with a touching neighbour holds the
    // neighbour's stem too, often the larger piece). Without one (a break right above the fork),
    // the largest piece; ties: nearest the fork's top centre (in the box's coordinates).
    const double fx = static_cast<double>(fork.centreX_px) - x0_;
    const double fy = static_cast<double>(stats.cutRow) - y0_;
    const ImageView<const std::uint16_t> labels = pieces_.labels();
    int best = -1;
    if (params_.pieceAtFork && rows > 0) {
        const std::uint16_t* last = labels.row(rows - 1);
        double nearest = 0.0;
        for (int x = 0; x < w; ++x) {
            if (last[x] == 0 || last[x] > pieces.size()) continue;
            const double dx = std::abs(static_cast<double>(x) - fx);
            if (best < 0 || dx < nearest) {
                best = static_cast<int>(last[x]) - 1;
                nearest = dx;
            }
        }
        stats.atFork = best >= 0;
    }
    double bestDistance = 0.0;
    for (std::size_t k = 0; k < pieces.size() && !stats.atFork; ++k) {
        const double dx = pieces[k].centreX() - fx;
        const double dy = pieces[k].centreY() - fy;
        const double d = dx * dx + dy * dy;
        const bool better =
            best < 0 || pieces[k].area > pieces[static_cast<std::size_t>(best)].area ||
            (pieces[k].area == pieces[static_cast<std::size_t>(best)].area && d < bestDistance);
        if (better) {
            best = static_cast<int>(k);
            bestDistance = d;
        }
    }
    const auto keep = static_cast<std::uint16_t>(best + 1);
    for (int y = 0; y < rows; ++y) {
        const std::uint16_t* in = labels.row(y);
        std::uint8_t* out = mask_.row(y);
        for (int x = 0; x < w; ++x) out[x] = best >= 0 && in[x] == keep ? 1 : 0;
    }
    stats.keptPixels = 0;
    if (best >= 0) {
        // The kept piece's own box: the stages after it work on no more than the stem.
        const morphology::Component& c = pieces[static_cast<std::size_t>(best)];
        mask_ = LabelView::unchecked(&mask_.at(c.x0, c.y0), c.x1 - c.x0 + 1, c.y1 - c.y0 + 1,
                                     mask_.strideBytes());
        x0_ += c.x0;
        y0_ += c.y0;
        stats.keptPixels = c.area;
    }
    stats.empty = stats.keptPixels < params_.minPixels;
    return stats;
}

}  // namespace pickline::pipelines
