#include "firmware/app/profiles/guava_pose_profile.hpp"

#include "firmware/app/profile_settings.hpp"

#include <cstdio>
#include <memory>
#include <new>

namespace pickline {

namespace {

void beginStage(void* timer, const char* stage) { static_cast<StageTimer*>(timer)->begin(stage); }
void endStage(void* timer) { static_cast<StageTimer*>(timer)->end(); }

}  // namespace

Status GuavaPoseProfile::configure(const Config& config, const Calibration& calibration, Arena& arena) {
    const pipelines::GuavaPoseParams params = guavaPoseParams(config, settings_);
    PICKLINE_TRY(pipeline_.configure(params, calibration.depth, calibration.colour,
                                     calibration.colourFromDepth, arena));
    auto fruits = arena.allocate<FruitPose>(params.maxFruits, "guava_pose.fruits");
    if (!fruits) return std::unexpected(fruits.error());
    fruits_ = *fruits;
    return {};
}

Status GuavaPoseProfile::process(const RgbdFrame& frame, ConstLabelView labels,
                                 FrameTargets& targets, StageTimer& timer) noexcept {
    if (labels.empty()) {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument,
                             "guava_pose needs a label map and this frame has none");
    }
    const pipelines::StageHooks hooks{&timer, beginStage, endStage};
    auto report = pipeline_.process(frame.depth, labels, fruits_, hooks);
    if (!report) return std::unexpected(report.error());
    report_ = *report;
    for (std::uint32_t i = 0; i < report_.fruits; ++i) targets.fruits.push(fruits_[i]);
    std::snprintf(targets.summary, sizeof targets.summary,
                  "%u fruits (%u without a branch, %u fallbacks), %u fruit points, %u segments from "
                  "%u skeleton points%s",
                  report_.fruits, report_.noBranch, report_.fallbacks, report_.fruitPoints.added,
                  report_.segments.segments, report_.branchPoints.added,
                  report_.partial ? ", partial: a capacity was reached" : "");
    return {};
}

std::unique_ptr<Profile> makeGuavaPoseProfile(const ProfileSettings& settings) {
    return std::make_unique<GuavaPoseProfile>(settings.guavaPose);
}

}  // namespace pickline
