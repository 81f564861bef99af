// The `guava_pose` profile: the guava fruit pose pipeline on every frame, one fruit pose per fruit
// (guava paper Sec. 2.2.2-2.2.4). Needs a label map (a segmenter, or the replay's truth labels
// with --segmenter truth).
#pragma once

#include <span>

#include "algorithms/pipelines/guava_pose/guava_pose_pipeline.hpp"
#include "firmware/app/profile.hpp"
#include "firmware/app/profiles/guava_pose_settings.hpp"

namespace pickline {

class GuavaPoseProfile final : public Profile {
public:
    explicit GuavaPoseProfile(const GuavaPoseSettings& settings) noexcept : settings_(settings) {}

    const char* name() const noexcept override { return "guava_pose"; }
    unsigned outputs() const noexcept override { return kTargetFruits; }
    bool needsLabels() const noexcept override { return true; }
    Status configure(const Config& config, const Calibration& calibration, Arena& arena) override;
    Status process(const RgbdFrame& frame, ConstLabelView labels, FrameTargets& targets,
                   StageTimer& timer) noexcept override;

    const pipelines::GuavaPoseReport& report() const noexcept { return report_; }

private:
    GuavaPoseSettings settings_;
    pipelines::GuavaPosePipeline pipeline_;
    std::span<FruitPose> fruits_;
    pipelines::GuavaPoseReport report_;
};

}  // namespace pickline
