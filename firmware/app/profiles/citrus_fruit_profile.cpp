#include "firmware/app/profiles/citrus_fruit_profile.hpp"

#include "firmware/app/profile_settings.hpp"

#include <cstdio>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>

namespace pickline {

namespace {

void beginStage(void* timer, const char* stage) { static_cast<StageTimer*>(timer)->begin(stage); }
void endStage(void* timer) { static_cast<StageTimer*>(timer)->end(); }

}  // namespace

Status CitrusFruitProfile::configure(const Config& config, const Calibration& calibration, Arena& arena) {
    pipelines::CitrusFruitParams params = citrusFruitParams(config, settings_);
    if (!settings_.svmPath.empty() && !svm_) {
        std::ifstream in(settings_.svmPath, std::ios::binary);
        if (!in) {
            return PICKLINE_FAIL(ErrorCode::kNotFound, "citrus_fruit.svm_path %s: cannot open the SVM model file",
                                 settings_.svmPath.c_str());
        }
        const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
        auto svm = pipelines::RbfSvm::parse(text, pipelines::kCitrusFeatureSize, settings_.svmPath.c_str());
        if (!svm) return std::unexpected(svm.error());
        svm_ = std::move(*svm);
    }
    params.svm = svm_ ? &*svm_ : nullptr;
    PICKLINE_TRY(pipeline_.configure(params, calibration.depth, calibration.colour, calibration.colourFromDepth,
                                     arena));
    auto fruits = arena.allocate<FruitPose>(static_cast<std::size_t>(config.limits.maxFruits), "citrus_fruit.fruits");
    if (!fruits) return std::unexpected(fruits.error());
    fruits_ = *fruits;
    return {};
}

Status CitrusFruitProfile::process(const RgbdFrame& frame, ConstLabelView labels, FrameTargets& targets,
                                   StageTimer& timer) noexcept {
    if (labels.empty()) {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument, "citrus_fruit needs a label map and this frame has none");
    }
    const pipelines::StageHooks hooks{&timer, beginStage, endStage};
    auto report = pipeline_.process(frame.depth, frame.colour, labels, fruits_, hooks);
    if (!report) return std::unexpected(report.error());
    report_ = *report;
    for (std::uint32_t i = 0; i < report_.fruits; ++i) targets.fruits.push(fruits_[i]);
    std::snprintf(targets.summary, sizeof targets.summary,
                  "%u fruits, %u candidates, %u clusters (d_c %.1f mm, %u small, %u rejected, %u outliers)%s",
                  report_.fruits, report_.candidates, report_.clustering.clusterCount, static_cast<double>(report_.clustering.dc_mm),
                  report_.smallClusters, report_.rejected, report_.clustering.outliers,
                  report_.candidateOverflow + report_.fruitOverflow > 0 ? ", partial: a capacity was reached" : "");
    return {};
}

std::unique_ptr<Profile> makeCitrusFruitProfile(const ProfileSettings& settings) {
    return std::make_unique<CitrusFruitProfile>(settings.citrusFruit);
}

}  // namespace pickline
