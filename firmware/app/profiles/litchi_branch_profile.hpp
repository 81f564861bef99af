// The `litchi_branch` profile: the litchi fruit-bearing branch pipeline on every frame, one
// picking line per fruit-bearing branch (litchi paper Sec. II-B). Needs a label map (a segmenter,
// or the replay's truth labels with --segmenter truth).
#pragma once

#include <span>

#include "algorithms/pipelines/litchi_branch/litchi_branch_pipeline.hpp"
#include "firmware/app/profile.hpp"
#include "firmware/app/profiles/litchi_branch_settings.hpp"

namespace pickline {

class LitchiBranchProfile final : public Profile {
public:
    explicit LitchiBranchProfile(const LitchiBranchSettings& settings) noexcept : settings_(settings) {}

    const char* name() const noexcept override { return "litchi_branch"; }
    unsigned outputs() const noexcept override { return kTargetLines; }
    bool needsLabels() const noexcept override { return true; }
    Status configure(const Config& config, const Calibration& calibration, Arena& arena) override;
    Status process(const RgbdFrame& frame, ConstLabelView labels, FrameTargets& targets,
                   StageTimer& timer) noexcept override;

    const pipelines::LitchiBranchReport& report() const noexcept { return report_; }

private:
    LitchiBranchSettings settings_;
    pipelines::LitchiBranchPipeline pipeline_;
    std::span<PickingLine> lines_;
    pipelines::LitchiBranchReport report_;
};

}  // namespace pickline
