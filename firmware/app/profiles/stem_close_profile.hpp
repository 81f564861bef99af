// The `stem_close` profile: the close shot of the litchi long/close paper on every frame. The bunch
// and bifurcate-stem instances come from the label map (segmentation/label_instances.hpp: classes
// 4 and 5 split into 8-connected instances; a segmenter with those classes, or --segmenter truth
// on a close-view replay); the stem_close pipeline turns them and the depth image into the
// fruit-bearing stem's positioning line, its picking point at the top end and the depth
// reference point at the main bifurcate stem.
//
// The frame's one line goes out as its picking line (frame_targets.hpp PickingLine: p0 = lower end,
// p1 = top = picking point, direction p0 -> p1 (up), confidence, support), depth camera frame. A
// frame where the stem is not found has no line and says why in its summary ("no bunch", ...);
// the frame itself is not an error. A user's instance-segmentation model plugs in through
// segmentation::InstanceSource (the pipeline takes any source's instances).
#pragma once

#include <memory>
#include <string>

#include "algorithms/pipelines/stem_close/stem_close_pipeline.hpp"
#include "algorithms/segmentation/label_instances.hpp"
#include "firmware/app/profile.hpp"
#include "firmware/app/profiles/stem_close_settings.hpp"

namespace pickline {

class StemCloseProfile final : public Profile {
public:
    explicit StemCloseProfile(const StemCloseSettings& settings) noexcept
        : settings_(settings), source_(stemCloseInstanceParams(settings)) {}

    const char* name() const noexcept override { return "stem_close"; }
    unsigned outputs() const noexcept override { return kTargetLines; }
    bool needsLabels() const noexcept override { return true; }
    // The instance source, the working range and the bunch rule.
    std::string details() const override;
    Status configure(const Config& config, const Calibration& calibration, Arena& arena) override;
    Status process(const RgbdFrame& frame, ConstLabelView labels, FrameTargets& targets,
                   StageTimer& timer) noexcept override;

    const pipelines::StemCloseResult& result() const noexcept { return result_; }
    const pipelines::StemClosePipeline& pipeline() const noexcept { return pipeline_; }

private:
    StemCloseSettings settings_;
    segmentation::LabelInstances source_;
    pipelines::StemClosePipeline pipeline_;
    pipelines::StemCloseResult result_;
};

}  // namespace pickline
