#include "firmware/app/profiles/litchi_branch_profile.hpp"

#include "firmware/app/profile_settings.hpp"

#include <cstdio>
#include <memory>
#include <new>

namespace pickline {

namespace {

void beginStage(void* timer, const char* stage) { static_cast<StageTimer*>(timer)->begin(stage); }
void endStage(void* timer) { static_cast<StageTimer*>(timer)->end(); }

}  // namespace

Status LitchiBranchProfile::configure(const Config& config, const Calibration& calibration,
                                      Arena& arena) {
    const pipelines::LitchiBranchParams params = litchiBranchParams(config, settings_);
    PICKLINE_TRY(pipeline_.configure(params, calibration.depth, calibration.colour,
                                     calibration.colourFromDepth, arena));
    const auto maxLines = static_cast<std::size_t>(config.limits.maxLines);
    auto lines = arena.allocate<PickingLine>(maxLines, "litchi_branch.lines");
    if (!lines) return std::unexpected(lines.error());
    lines_ = *lines;
    return {};
}

Status LitchiBranchProfile::process(const RgbdFrame& frame, ConstLabelView labels,
                                    FrameTargets& targets, StageTimer& timer) noexcept {
    if (labels.empty()) {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument,
                             "litchi_branch needs a label map and this frame has none");
    }
    const pipelines::StageHooks hooks{&timer, beginStage, endStage};
    auto report = pipeline_.process(frame.depth, labels, lines_, hooks);
    if (!report) return std::unexpected(report.error());
    report_ = *report;
    for (std::uint32_t i = 0; i < report_.lines.fitted; ++i) targets.lines.push(lines_[i]);
    std::snprintf(targets.summary, sizeof targets.summary,
                  "%u lines, %u skeleton px, %u clusters (%s, K=%u, Eps=%.1f mm, MinPts=%u)%s",
                  report_.lines.fitted, report_.skeletonPixels, report_.clustering.clusterCount,
                  clustering::adaptiveStatusName(report_.clustering.status), report_.clustering.chosenK,
                  report_.clustering.eps_mm, report_.clustering.minPts,
                  report_.partial ? ", partial: a capacity was reached" : "");
    return {};
}

std::unique_ptr<Profile> makeLitchiBranchProfile(const ProfileSettings& settings) {
    return std::make_unique<LitchiBranchProfile>(settings.litchiBranch);
}

}  // namespace pickline
