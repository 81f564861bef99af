// The `bunch_survey` profile: the far survey of the litchi long/close paper on every frame. The
// fruit detector (detection/dnn_detector.hpp, [bunch_survey] detector_model) runs on the colour
// image, then the bunch survey pipeline: a 3D point per fruit, DBSCAN bunches, their boxes, the
// picking order and a close-range viewpoint each. Needs no label map.
//
// The bunch list goes out as the frame's bunches (frame_targets.hpp BunchTarget: axis-aligned box,
// fruit count, order, approach = the viewpoint in the camera frame), in picking order. The
// PCA-oriented boxes and the robot-frame viewpoints stay in the pipeline's result (bunches()).
// Robot frame: [hand_eye]; with hand_eye.to = "none" it is the camera frame (identity), which the
// start-up summary says. Eye-in-hand (to = "flange"): the flange at the survey pose.
#pragma once

#include <memory>
#include <span>
#include <vector>

#include "algorithms/detection/dnn_detector.hpp"
#include "algorithms/pipelines/bunch_survey/bunch_survey_pipeline.hpp"
#include "firmware/app/profile.hpp"
#include "firmware/app/profiles/bunch_survey_settings.hpp"

namespace pickline {

class BunchSurveyProfile final : public Profile {
public:
    explicit BunchSurveyProfile(const BunchSurveySettings& settings) noexcept : settings_(settings) {}

    const char* name() const noexcept override { return "bunch_survey"; }
    unsigned outputs() const noexcept override { return kTargetBunches; }
    bool needsLabels() const noexcept override { return false; }
    // The detector and its model card.
    std::string details() const override;
    // Loads the detector on the first call (start-up), then carves every buffer.
    Status configure(const Config& config, const Calibration& calibration, Arena& arena) override;
    Status process(const RgbdFrame& frame, ConstLabelView labels, FrameTargets& targets,
                   StageTimer& timer) noexcept override;

    const pipelines::BunchSurveyPipeline& pipeline() const noexcept { return pipeline_; }
    const pipelines::BunchSurveyReport& report() const noexcept { return report_; }
    bool robotFrameIsCameraFrame() const noexcept { return robotIsCamera_; }

private:
    BunchSurveySettings settings_;
    std::unique_ptr<detection::DnnDetector> detector_;
    pipelines::BunchSurveyPipeline pipeline_;
    FixedVector<detection::Detection> detections_;
    pipelines::BunchSurveyReport report_;
    detection::YoloDecodeStats detectStats_;
    bool robotIsCamera_ = true;
};

}  // namespace pickline
