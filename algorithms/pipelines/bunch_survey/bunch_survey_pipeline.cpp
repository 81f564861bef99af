#include "algorithms/pipelines/bunch_survey/bunch_survey_pipeline.hpp"

namespace pickline::pipelines {

Status BunchSurveyPipeline::configure(const BunchSurveyParams& params, const CameraModel& depthCamera,
                                      const CameraModel& colourCamera, const RigidTransform& colourFromDepth,
                                      Arena& arena) noexcept {
    PICKLINE_TRY(params.viewpoint.validate());
    PICKLINE_TRY(params.robotFromCamera.validate("bunch survey: robotFromCamera"));
    params_ = params;
    registration::RegistrationParams reg = params.registration;
    reg.gatherLabels = false;  // no label map: depth only
    PICKLINE_TRY(registration_.configure(reg, depthCamera, colourCamera, colourFromDepth, arena));
    PICKLINE_TRY(grid_.configure(params.grid, depthCamera, colourCamera, colourFromDepth, arena));
    PICKLINE_TRY(boxCentres_.configure(params.centres, colourCamera, arena));
    BunchBoxParams boxParams = params.bunches;
    boxParams.surfacePoints = params.centres.centre == detection::CentreDepth::kSurface;
    PICKLINE_TRY(boxes_.configure(boxParams, arena));
    auto centres = PointCloud::create(arena, params.bunches.maxFruits, "bunch_survey.fruit_centres");
    if (!centres) return std::unexpected(centres.error());
    centres_ = *centres;
    auto radius = arena.allocate<float>(params.bunches.maxFruits, "bunch_survey.fruit_radius");
    if (!radius) return std::unexpected(radius.error());
    radius_ = *radius;
    auto boxes = arena.allocate<BunchBox>(params.bunches.maxBunches, "bunch_survey.boxes");
    if (!boxes) return std::unexpected(boxes.error());
    boxOut_ = *boxes;
    auto bunches = arena.allocate<SurveyBunch>(params.bunches.maxBunches, "bunch_survey.bunches");
    if (!bunches) return std::unexpected(bunches.error());
    bunches_ = *bunches;
    count_ = 0;
    return {};
}

Expected<BunchSurveyReport> BunchSurveyPipeline::process(ConstDepthView depth,
                                                         std::span<const detection::Detection> detections,
                                                         const StageHooks& hooks) noexcept {
    count_ = 0;
    BunchSurveyReport report;
    report.detections = static_cast<std::uint32_t>(detections.size());
    {
        HookedStage stage(hooks, "registration");
        auto r = registration_.process(depth, ConstLabelView{});
        if (!r) return std::unexpected(r.error());
        report.registration = *r;
        auto g = grid_.processDepth(registration_.xyz(), registration_.colourPixels(), registration_.colourZ());
        if (!g) return std::unexpected(g.error());
        report.grid = *g;
    }
    {
        HookedStage stage(hooks, "centres");
        auto c = boxCentres_.process(detections, grid_, centres_, radius_);
        if (!c) return std::unexpected(c.error());
        report.centres = *c;
    }
    {
        HookedStage stage(hooks, "bunches");
        auto b = boxes_.process(centres_, radius_, boxOut_);
        if (!b) return std::unexpected(b.error());
        report.bunches = *b;
    }
    {
        HookedStage stage(hooks, "viewpoints");
        for (std::uint32_t k = 0; k < report.bunches.bunches; ++k) {
            SurveyBunch& s = bunches_[k];
            s.box = boxOut_[k];
            s.viewpoint = closeViewpoint(s.box, params_.viewpoint, params_.robotFromCamera);
            report.clampedViewpoints += s.viewpoint.clamped ? 1u : 0u;
        }
        count_ = report.bunches.bunches;
    }
    report.partial = report.centres.overflow > 0 || report.bunches.overflow > 0;
    return report;
}

}  // namespace pickline::pipelines
