#include "algorithms/pipelines/litchi_branch/litchi_branch_pipeline.hpp"

#include "algorithms/registration/mask_points.hpp"

#include <cstring>

namespace pickline::pipelines {

namespace {

Expected<LabelView> carveLabelMap(Arena& arena, int width, int height, const char* name) noexcept {
    const auto pixels = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
    auto span = arena.allocate<std::uint8_t>(pixels, name);
    if (!span) return std::unexpected(span.error());
    return LabelView::packed(span->data(), width, height);
}

// Depth pixels per cell of the image stages' grid along x: converts the paper's depth-resolution
// window sizes into cells.
double cellsPerDepthPixel(const LitchiBranchParams& params, const CameraModel& depthCamera,
                          const CameraModel& colourCamera) noexcept {
    if (params.geometry == LitchiBranchGeometry::kDepthAligned) return 1.0;
    return colourCamera.intrinsics.fx / depthCamera.intrinsics.fx / params.grid.scale;
}

int oddAtLeastOne(double v) noexcept {
    int n = static_cast<int>(v + 0.5);
    if (n < 1) n = 1;
    return n % 2 == 0 ? n + 1 : n;
}

}  // namespace

Status LitchiBranchPipeline::configureImageStages(const LitchiBranchParams& params, int w, int h,
                                                  Arena& arena) noexcept {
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
    return {};
}

Status LitchiBranchPipeline::configure(const LitchiBranchParams& params,
                                       const CameraModel& depthCamera,
                                       const CameraModel& colourCamera,
                                       const RigidTransform& colourFromDepth, Arena& arena) noexcept {
    if (params.pointRadius < 0 || params.pointRadius > params.grid.maxLookupRadius) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange,
                             "litchi branch: pointRadius %d must be 0..grid.maxLookupRadius (%d)",
                             params.pointRadius, params.grid.maxLookupRadius);
    }
    geometry_ = params.geometry;
    holeFillOnGrid_ = params.holeFillOnGrid;
    removeThick_ = params.removeThickBranches;
    pointsAlongTwig_ = params.pointsAlongTwig;
    pointRadius_ = params.pointRadius;
    // kColourGrid needs the XYZ planes and projections only; the depth-resolution label map is the
    // paper geometry's input (and a diagnostic), gathered there.
    registration::RegistrationParams registration = params.registration;
    if (geometry_ == LitchiBranchGeometry::kColourGrid) registration.gatherLabels = false;
    PICKLINE_TRY(registration_.configure(registration, depthCamera, colourCamera, colourFromDepth,
                                         arena));
    int w = depthCamera.intrinsics.width;
    int h = depthCamera.intrinsics.height;
    if (geometry_ == LitchiBranchGeometry::kColourGrid) {
        PICKLINE_TRY(grid_.configure(params.grid, depthCamera, colourCamera, colourFromDepth, arena));
        w = grid_.width();
        h = grid_.height();
        morphology::ThickBranchParams thick = params.thickBranches;
        thick.fallbackDepth_mm = static_cast<float>(params.registration.minDepth_mm);
        thick.farDepth_mm = static_cast<float>(params.registration.maxDepth_mm);
        // gridDepthAt() gives registered depths, inside the working range.
        thick.nearDepth_mm = static_cast<float>(params.registration.minDepth_mm);
        PICKLINE_TRY(thick_.configure(thick, grid_.focalX(), w, h, arena));
        if (!pointsAlongTwig_) {
            const auto depthPixels = static_cast<std::size_t>(depthCamera.intrinsics.width) *
                                     static_cast<std::size_t>(depthCamera.intrinsics.height);
            auto stamps = arena.allocate<std::uint32_t>(depthPixels, "litchi_branch.sample_stamps");
            if (!stamps) return std::unexpected(stamps.error());
            sampleStamp_ = *stamps;
            stamp_ = 0;
        } else {
            registration::SkeletonPointsParams sp = params.skeletonPoints;
            sp.searchRadius = params.pointRadius;
            PICKLINE_TRY(skeletonPoints_.configure(sp, colourCamera, params.grid.scale,
                                                   colourFromDepth, w, h, arena));
        }
    }
    // The paper's windows are in depth pixels; 0 asks for them converted to this geometry.
    const double cells = cellsPerDepthPixel(params, depthCamera, colourCamera);
    LitchiBranchParams stages = params;
    if (stages.fruitlessTwigs.windowSize == 0) stages.fruitlessTwigs.windowSize = oddAtLeastOne(7.0 * cells);
    if (stages.burrs.maxSpurLength == 0) {
        stages.burrs.maxSpurLength = static_cast<int>(skeleton::BurrRemovalParams{}.maxSpurLength * cells + 0.5);
    }
    PICKLINE_TRY(configureImageStages(stages, w, h, arena));
    const std::size_t maxPoints = params.clustering.maxPoints;
    auto cloud = PointCloud::create(arena, maxPoints, "litchi_branch.skeleton_points");
    if (!cloud) return std::unexpected(cloud.error());
    cloud_ = *cloud;
    auto labels = arena.allocate<std::int32_t>(maxPoints, "litchi_branch.cluster_labels");
    if (!labels) return std::unexpected(labels.error());
    clusterLabels_ = *labels;
    PICKLINE_TRY(clustering_.configure(params.clustering, arena));
    PICKLINE_TRY(lines_.configure(params.lines, arena));
    if (geometry_ == LitchiBranchGeometry::kColourGrid) {
        PICKLINE_TRY(acceptance_.configure(params.acceptance, colourCamera.intrinsics, colourFromDepth,
                                           params.grid.scale));
    } else {
        PICKLINE_TRY(acceptance_.configure(params.acceptance, depthCamera.intrinsics,
                                           RigidTransform::identity(), 1));
    }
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
    ConstLabelView stageInput = registration_.alignedLabels();
    if (geometry_ == LitchiBranchGeometry::kColourGrid) {
        HookedStage stage(hooks, "colour_grid");
        auto g = grid_.process(colourLabels, registration_.xyz(), registration_.colourPixels(),
                               registration_.colourZ());
        if (!g) return std::unexpected(g.error());
        report.grid = *g;
        stageInput = grid_.labels();
    }
    if (geometry_ == LitchiBranchGeometry::kDepthAligned || holeFillOnGrid_) {
        HookedStage stage(hooks, "hole_fill");
        PICKLINE_TRY(holeFill_.process(stageInput, filled_));
        report.holePixelsFilled = holeFill_.stats().pixelsFilled;
        stageInput = filled_;
    }
    if (geometry_ == LitchiBranchGeometry::kColourGrid && removeThick_) {
        HookedStage stage(hooks, "thick_branches");
        PICKLINE_TRY(thick_.process(stageInput, filled_, {this, &LitchiBranchPipeline::gridDepthAt}));
        report.thickPixelsRemoved = thick_.stats().removedPixels;
        stageInput = filled_;
    }
    if (stageInput.data() != filled_.data()) {
        for (int y = 0; y < filled_.height(); ++y) {
            std::memcpy(filled_.row(y), stageInput.row(y), static_cast<std::size_t>(filled_.width()));
        }
    }
    {
        HookedStage stage(hooks, "fruitless_twigs");
        PICKLINE_TRY(fruitlessTwigs_.process(filled_, mask_));
        report.twigRegions = fruitlessTwigs_.stats().regions;
        report.twigRegionsKept = fruitlessTwigs_.stats().regionsKept;
    }
    // Thinning, burrs and pruning on the bounding box of the kept twigs: outside it the mask is
    // background, which is what these stages take beyond an image's edge, so the result is the same.
    const morphology::FruitlessTwigStats& kept = fruitlessTwigs_.stats();
    const LabelView box = kept.keptX1 < kept.keptX0
                              ? LabelView{}
                              : LabelView::unchecked(mask_.row(kept.keptY0) + kept.keptX0,
                                                     kept.keptX1 - kept.keptX0 + 1,
                                                     kept.keptY1 - kept.keptY0 + 1, mask_.strideBytes());
    {
        HookedStage stage(hooks, "thinning");
        if (!box.empty()) PICKLINE_TRY(thinning_.process(box, box));
    }
    {
        HookedStage stage(hooks, "burrs");
        if (!box.empty()) PICKLINE_TRY(burrs_.process(box, box));
    }
    {
        HookedStage stage(hooks, "pruning");
        if (!box.empty()) PICKLINE_TRY(pruning_.process(box, box));
    }
    {
        HookedStage stage(hooks, "points");
        if (geometry_ == LitchiBranchGeometry::kColourGrid && pointsAlongTwig_) {
            auto p = skeletonPoints_.process(mask_, grid_, registration_.xyz(), cloud_);
            if (!p) return std::unexpected(p.error());
            report.skeletonPoints = *p;
            report.points.maskPixels = p->maskPixels;
            report.points.added = p->added;
            report.points.overflow = p->overflow;
        } else {
            auto p = geometry_ == LitchiBranchGeometry::kColourGrid
                         ? gridPoints()
                         : registration::maskToPoints(mask_, registration_.xyz(), cloud_);
            if (!p) return std::unexpected(p.error());
            report.points = *p;
        }
        report.skeletonPixels = report.points.maskPixels;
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
    {
        HookedStage stage(hooks, "acceptance");
        const FruitSamples fruit =
            geometry_ == LitchiBranchGeometry::kColourGrid
                ? FruitSamples{grid_.labels(), &grid_, registration_.xyz()}
                : FruitSamples{registration_.alignedLabels(), nullptr, registration_.xyz()};
        auto a = acceptance_.process(lines, report.lines.fitted, fruit);
        if (!a) return std::unexpected(a.error());
        report.acceptance = *a;
        report.lines.fitted = a->accepted;
    }
    report.partial = report.points.overflow > 0 || report.lines.overflow > 0;
    return report;
}

float LitchiBranchPipeline::gridDepthAt(const void* context, int x, int y) noexcept {
    const auto* self = static_cast<const LitchiBranchPipeline*>(context);
    const std::uint32_t sample = self->grid_.lookup(x, y, self->pointRadius_, -1);
    if (sample == registration::ColourGridRegistration::kNoSample) return 0.0f;
    return self->registration_.xyz().z_mm.data()[sample];
}

// Each skeleton cell takes the nearest depth sample that landed on twig; a sample already taken by
// another cell is not added twice (duplicates would put zero distances into the K-ANN means).
Expected<registration::MaskPointsStats> LitchiBranchPipeline::gridPoints() noexcept {
    if (++stamp_ == 0) {
        std::fill(sampleStamp_.begin(), sampleStamp_.end(), 0u);
        stamp_ = 1;
    }
    cloud_.clear();
    registration::MaskPointsStats stats;
    const registration::XyzPlanes xyz = registration_.xyz();
    const float* xs = xyz.x_mm.data();
    const float* ys = xyz.y_mm.data();
    const float* zs = xyz.z_mm.data();
    const int twig = static_cast<int>(kLabelTwig);
    for (int y = 0; y < mask_.height(); ++y) {
        const std::uint8_t* m = mask_.row(y);
        for (int x = 0; x < mask_.width(); ++x) {
            if (m[x] == 0) continue;
            ++stats.maskPixels;
            const std::uint32_t sample = grid_.lookup(x, y, pointRadius_, twig);
            if (sample == registration::ColourGridRegistration::kNoSample) {
                ++stats.noDepth;
                continue;
            }
            if (sampleStamp_[sample] == stamp_) continue;
            sampleStamp_[sample] = stamp_;
            const auto cell = static_cast<std::uint32_t>(y * mask_.width() + x);
            if (cloud_.push(xs[sample], ys[sample], zs[sample], cell)) {
                ++stats.added;
            } else {
                ++stats.overflow;
            }
        }
    }
    return stats;
}

}  // namespace pickline::pipelines
