#include "firmware/app/profiles/bunch_survey_profile.hpp"

#include <cstdio>

#include "firmware/app/hand_eye.hpp"
#include "firmware/app/profile_settings.hpp"

namespace pickline {

namespace {

void beginStage(void* timer, const char* stage) { static_cast<StageTimer*>(timer)->begin(stage); }
void endStage(void* timer) { static_cast<StageTimer*>(timer)->end(); }

}  // namespace

Status BunchSurveyProfile::configure(const Config& config, const Calibration& calibration, Arena& arena) {
    if (!detector_) {
        if (settings_.detectorModel.empty()) {
            return PICKLINE_FAIL(ErrorCode::kNotFound,
                                 "%s: profile bunch_survey needs bunch_survey.detector_model, a YOLOv5-layout ONNX "
                                 "model with its card beside it (docs/models.md)",
                                 config.sourceName.c_str());
        }
        auto det = detection::DnnDetector::load(settings_.detectorModel);
        if (!det) return std::unexpected(det.error());
        detector_ = std::make_unique<detection::DnnDetector>(std::move(*det));
    }
    pipelines::BunchSurveyParams params = bunchSurveyParams(config, settings_);
    auto robot = handEyeTransform(config.handEye);
    if (!robot) return std::unexpected(robot.error());
    params.robotFromCamera = *robot;
    robotIsCamera_ = config.handEye.to == HandEyeKind::kNone;
    const Intrinsics& colour = calibration.colour.intrinsics;
    PICKLINE_TRY(detector_->configure(colour.width, colour.height, settings_.maxDetections, arena));
    auto storage = arena.allocate<detection::Detection>(settings_.maxDetections, "bunch_survey.detections");
    if (!storage) return std::unexpected(storage.error());
    detections_ = FixedVector<detection::Detection>(*storage);
    return pipeline_.configure(params, calibration.depth, calibration.colour, calibration.colourFromDepth, arena);
}

Status BunchSurveyProfile::process(const RgbdFrame& frame, ConstLabelView, FrameTargets& targets,
                                   StageTimer& timer) noexcept {
    if (frame.colour.empty()) {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument, "bunch_survey needs a colour image and this frame has none");
    }
    {
        timer.begin("detector");
        auto d = detector_->detect(frame.colour, detections_);
        timer.end();
        if (!d) return std::unexpected(d.error());
        detectStats_ = *d;
    }
    const pipelines::StageHooks hooks{&timer, beginStage, endStage};
    auto report = pipeline_.process(frame.depth, detections_.span(), hooks);
    if (!report) return std::unexpected(report.error());
    report_ = *report;
    for (const pipelines::SurveyBunch& b : pipeline_.bunches()) {
        BunchTarget t;
        t.id = b.box.id;
        t.boxMin_mm = b.box.min_mm;
        t.boxMax_mm = b.box.max_mm;
        t.fruitCount = b.box.fruitCount;
        t.order = b.box.order;
        t.approach_mm = b.viewpoint.camera_mm;
        t.approachRobot_mm = b.viewpoint.robot_mm;
        t.hasRobotFrame = !robotIsCamera_;
        t.obbCentre_mm = b.box.obbCentre_mm;
        t.obbAxes = b.box.obbAxes;
        t.obbHalfExtent_mm = b.box.obbHalfExtent_mm;
        targets.bunches.push(t);
    }
    std::snprintf(targets.summary, sizeof targets.summary,
                  "%u detections (%u suppressed), %u fruit points (%u without depth), %u of them in no bunch%s%s",
                  detectStats_.kept, detectStats_.suppressed, report_.centres.located, report_.centres.noDepth,
                  report_.bunches.noise,
                  report_.clampedViewpoints > 0 ? ", viewpoints clamped to the working range" : "",
                  report_.partial || detectStats_.capped > 0 ? ", partial: a capacity was reached" : "");
    return {};
}

std::unique_ptr<Profile> makeBunchSurveyProfile(const ProfileSettings& settings) {
    return std::make_unique<BunchSurveyProfile>(settings.bunchSurvey);
}

std::string BunchSurveyProfile::details() const {
    if (!detector_) return {};
    return std::string("    detector: ") + detector_->description() + "\n" + detector_->details();
}

}  // namespace pickline
