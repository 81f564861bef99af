#include "algorithms/pipelines/litchi_branch/litchi_branch_pipeline.hpp"

#include "algorithms/registration/mask_points.hpp"

namespace pickline::pipelines {

namespace {

Expected<LabelView> carveLabelMap(Arena& arena, int width, int height, const char* name) noexcept {
    const auto pixels = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
    auto span = arena.allocate<std::uint8_t>(pixels, name);
    if (!span) return std::unexpected(span.error());
    return LabelView::packed(span->data(), width, height);
}

}  // namespace

Status LitchiBranchPipeline::configure(const LitchiBranchParams& params,
                                       const CameraModel& depthCamera,
                                       const CameraModel& colourCamera,
                                       const RigidTransform& colourFromDepth, Arena& arena) noexcept {
    const int w = depthCamera.intrinsics.width;
    const int h = depthCamera.intrinsics.height;
    PICKLINE_TRY(registration_.configure(params.registration, depthCamera, colourCamera,
                                         colourFromDepth, arena));
    PICKLINE_TRY(holeFill_.configure(params.holeFill, w, h, arena));
    PICKLINE_TRY(fruitlessTwigs_.configure(params.fruitlessTwigs, w, h, arena));
    PICKLINE_TRY(thinning_.configure(params.thinning, w, h, arena));
    PICKLINE_TRY(burrs_.configure(params.burrs, w, h, arena));
    PICKLINE_TRY(pruning_.configure(params.pruning, w, h, arena));
    auto filled = carveLabelMap(arena, w, h, "litchi_branch.filled_labels");
    if (!filled) return std::unexpected(filled.error());
    filled_ = *filled;
    auto mask = carveLabelMap(arena, w, h, "litchi_branch.twig_mask");
    if (!mask) return std::unexpected(mask.error());
    mask_ = *mask;
    const std::size_t maxPoints = params.clustering.maxPoints;
    auto cloud = PointCloud::create(arena, maxPoints, "litchi_branch.skeleton_points");
    if (!cloud) return std::unexpected(cloud.error());
    cloud_ = *cloud;
    auto labels = arena.allocate<std::int32_t>(maxPoints, "litchi_branch.cluster_labels");
    if (!labels) return std::unexpected(labels.error());
    clusterLabels_ = *labels;
    PICKLINE_TRY(clustering_.configure(params.clustering, arena));
    PICKLINE_TRY(lines_.configure(params.lines, arena));
    return {};
}

Expected<LitchiBranchReport> LitchiBranchPipeline::process(ConstDepthView depth,
                                                           ConstLabelView colourLabels,
                                                           std::span<PickingLine> lines,
                                                           const StageHooks& hooks) noexcept {
    LitchiBranchReport report;
    {
        HookedStage stage(hooks, "registration");
        auto r = registration_.process(depth, colourLabels);
        if (!r) return std::unexpected(r.error());
        report.registration = *r;
    }
    {
        HookedStage stage(hooks, "hole_fill");
        PICKLINE_TRY(holeFill_.process(registration_.alignedLabels(), filled_));
        report.holePixelsFilled = holeFill_.stats().pixelsFilled;
    }
    {
        HookedStage stage(hooks, "fruitless_twigs");
        PICKLINE_TRY(fruitlessTwigs_.process(filled_, mask_));
        report.twigRegions = fruitlessTwigs_.stats().regions;
        report.twigRegionsKept = fruitlessTwigs_.stats().regionsKept;
    }
    {
        HookedStage stage(hooks, "thinning");
        PICKLINE_TRY(thinning_.process(mask_, mask_));
    }
    {
        HookedStage stage(hooks, "burrs");
        PICKLINE_TRY(burrs_.process(mask_, mask_));
    }
    {
        HookedStage stage(hooks, "pruning");
        PICKLINE_TRY(pruning_.process(mask_, mask_));
    }
    {
        HookedStage stage(hooks, "points");
        auto p = registration::maskToPoints(mask_, registration_.xyz(), cloud_);
        if (!p) return std::unexpected(p.error());
        report.points = *p;
        report.skeletonPixels = p->maskPixels;
    }
    {
        HookedStage stage(hooks, "clustering");
        auto c = clustering_.process(cloud_, clusterLabels_);
        if (!c) return std::unexpected(c.error());
        report.clustering = *c;
    }
    {
        HookedStage stage(hooks, "lines");
        auto l = lines_.process(cloud_, clusterLabels_, report.clustering.clusterCount, lines);
        if (!l) return std::unexpected(l.error());
        report.lines = *l;
    }
    report.partial = report.points.overflow > 0 || report.lines.overflow > 0;
    return report;
}

}  // namespace pickline::pipelines
