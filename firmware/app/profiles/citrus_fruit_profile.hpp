// The `citrus_fruit` profile: the citrus fruit pipeline on every frame, one fruit pose (centre
// and radius) per fruit (citrus paper Sec. 2.2). Needs a label map: the GMM-Bayes segmenter
// (--segmenter gmm) or the replay's truth labels (--segmenter truth).
#pragma once

#include <optional>
#include <span>

#include "algorithms/pipelines/citrus_fruit/citrus_fruit_pipeline.hpp"
#include "firmware/app/profile.hpp"
#include "firmware/app/profiles/citrus_fruit_settings.hpp"

namespace pickline {

class CitrusFruitProfile final : public Profile {
public:
    explicit CitrusFruitProfile(const CitrusFruitSettings& settings) noexcept : settings_(settings) {}

    const char* name() const noexcept override { return "citrus_fruit"; }
    unsigned outputs() const noexcept override { return kTargetFruits; }
    bool needsLabels() const noexcept override { return true; }
    Status configure(const Config& config, const Calibration& calibration, Arena& arena) override;
    Status process(const RgbdFrame& frame, ConstLabelView labels, FrameTargets& targets,
                   StageTimer& timer) noexcept override;

    const pipelines::CitrusFruitReport& report() const noexcept { return report_; }

private:
    CitrusFruitSettings settings_;
    std::optional<pipelines::RbfSvm> svm_;  // read from svm_path at start-up
    pipelines::CitrusFruitPipeline pipeline_;
    std::span<FruitPose> fruits_;
    pipelines::CitrusFruitReport report_;
};

}  // namespace pickline
