#include "algorithms/pipelines/stem_close/stem_line.hpp"

namespace pickline::pipelines {

Status StemLine::configure(const StemLineParams& params, int maxWidth, int maxHeight,
                           Arena& arena) noexcept {
    if (params.minSupport < 2 || params.maxPathPixels < params.minSupport) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange,
                             "stem line: minSupport %u must be 2..maxPathPixels (%u)",
                             params.minSupport, params.maxPathPixels);
    }
    PICKLINE_TRY(thinning_.configure(params.thinning, maxWidth, maxHeight, arena));
    PICKLINE_TRY(burrs_.configure(params.burrs, maxWidth, maxHeight, arena));
    PICKLINE_TRY(pruning_.configure(params.pruning, maxWidth, maxHeight, arena));
    fitting::PcaLineParams pca;
    pca.minSupport = params.minSupport;
    pca.maxClusters = 1;
    PICKLINE_TRY(pca_.configure(pca, arena));
    auto storage = arena.allocate<std::uint8_t>(
        static_cast<std::size_t>(maxWidth) * static_cast<std::size_t>(maxHeight),
        "stem_line.skeleton");
    if (!storage) return std::unexpected(storage.error());
    auto points = PointCloud::create(arena, params.maxPathPixels, "stem_line.points");
    if (!points) return std::unexpected(points.error());
    auto zeros = arena.allocate<std::int32_t>(params.maxPathPixels, "stem_line.labels");
    if (!zeros) return std::unexpected(zeros.error());
    storage_ = *storage;
    points_ = *points;
    zeros_ = *zeros;
    params_ = params;
    maxWidth_ = maxWidth;
    maxHeight_ = maxHeight;
    return {};
}

Expected<StemLineStats> StemLine::process(ConstLabelView stem, int x0, int y0,
                                          const CameraModel& colour, float z_mm, float zPerRow_mm,
                                          float refRow, PickingLine& line,
                                          StemLine2d& image) noexcept {
    if (storage_.empty())
        return PICKLINE_FAIL(ErrorCode::kInternal, "stem line: process before configure");
    if (stem.empty())
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument, "stem line: empty stem mask");
    if (!(z_mm > 0.0f)) {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument,
                             "stem line: reference depth %g mm is not positive",
                             static_cast<double>(z_mm));
    }
    StemLineStats stats;
    if (stem.width() > maxWidth_ || stem.height() > maxHeight_) {
        stats.tooLarge = true;
        return stats;
    }
    skeleton_ = LabelView::packed(storage_.data(), stem.width(), stem.height());
    PICKLINE_TRY(thinning_.process(stem, skeleton_));
    PICKLINE_TRY(burrs_.process(skeleton_, skeleton_));
    if (params_.prune) PICKLINE_TRY(pruning_.process(skeleton_, skeleton_));

    points_.clear();
    for (int y = 0; y < skeleton_.height(); ++y) {
        const std::uint8_t* row = skeleton_.row(y);
        const double z = static_cast<double>(z_mm) +
                         static_cast<double>(zPerRow_mm) *
                             (static_cast<double>(y0 + y) - static_cast<double>(refRow));
        if (!(z > 0.0)) continue;
        for (int x = 0; x < skeleton_.width(); ++x) {
            if (row[x] == 0) continue;
            ++stats.skeletonPixels;
            const Eigen::Vector3d p = colour.backproject(x0 + x, y0 + y, z);
            const auto pixel =
                static_cast<std::uint32_t>((y0 + y) * colour.intrinsics.width + x0 + x);
            if (!points_.push(static_cast<float>(p.x()), static_cast<float>(p.y()),
                              static_cast<float>(p.z()), pixel)) {
                ++stats.overflow;
            }
        }
    }
    const std::size_t n = points_.size();
    for (std::size_t i = 0; i < n; ++i) zeros_[i] = 0;
    PickingLine fitted;
    auto pca = pca_.process(points_, zeros_.first(n), 1, std::span<PickingLine>(&fitted, 1));
    if (!pca) return std::unexpected(pca.error());
    if (pca->fitted == 0) return stats;
    // As every picking line (algorithms/core/targets.hpp, the LINE message): p0 the lower end, p1
    // the upper, direction p0 -> p1 (up); the picking point is the top end.
    line = PickingLine{};
    line.clusterId = 0;
    line.p0_mm = fitted.p0_mm;
    line.p1_mm = fitted.p1_mm;
    line.pickingPoint_mm = line.p1_mm;
    line.direction = fitted.direction;
    line.confidence = fitted.confidence;
    line.support = fitted.support;
    Eigen::Vector2d top, bottom;
    colour.project(line.p1_mm.cast<double>(), top);
    colour.project(line.p0_mm.cast<double>(), bottom);
    image.top_px = top.cast<float>();
    image.bottom_px = bottom.cast<float>();
    stats.fitted = true;
    return stats;
}

}  // namespace pickline::pipelines
