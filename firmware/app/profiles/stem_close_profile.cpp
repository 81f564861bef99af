#include "firmware/app/profiles/stem_close_profile.hpp"

#include <cstdio>

#include "firmware/app/profile_settings.hpp"

namespace pickline {

namespace {

void beginStage(void* timer, const char* stage) {
    static_cast<StageTimer*>(timer)->begin(stage);
}
void endStage(void* timer) {
    static_cast<StageTimer*>(timer)->end();
}

}  // namespace

Status StemCloseProfile::configure(const Config&, const Calibration& calibration, Arena& arena) {
    const Intrinsics& colour = calibration.colour.intrinsics;
    PICKLINE_TRY(source_.configure(colour.width, colour.height, arena));
    return pipeline_.configure(stemCloseParams(settings_), calibration.depth, calibration.colour,
                               calibration.colourFromDepth, arena);
}

Status StemCloseProfile::process(const RgbdFrame& frame, ConstLabelView labels,
                                 FrameTargets& targets, StageTimer& timer) noexcept {
    if (labels.empty()) {
        return PICKLINE_FAIL(
            ErrorCode::kInvalidArgument,
            "stem_close needs a label map with the bunch (4) and bifurcate-stem (5) classes "
            "and this frame has none");
    }
    timer.begin("instances");
    auto instances = source_.process(frame.colour, labels);
    timer.end();
    if (!instances) return std::unexpected(instances.error());
    const pipelines::StageHooks hooks{&timer, beginStage, endStage};
    auto result = pipeline_.process(frame.depth, *instances, hooks);
    if (!result) return std::unexpected(result.error());
    result_ = *result;
    const char* notes = (result_.flags & pipelines::kStemCloseBroken)
                            ? ", stem mask in pieces: the largest used"
                            : "";
    if (!result_.found()) {
        std::snprintf(targets.summary, sizeof targets.summary,
                      "no stem line: %s (%u bunches, %u bifurcate stems, %u inside the bunch, %u "
                      "depth samples)",
                      pipelines::stemCloseFailure(result_.flags), result_.bunches, result_.forks,
                      result_.forksInside, result_.depthSamples);
        return {};
    }
    targets.lines.push(result_.line);
    std::snprintf(targets.summary, sizeof targets.summary,
                  "stem line %u px, picking point (%.0f, %.0f) px at %.1f mm, %u of %u bifurcate "
                  "stems inside the "
                  "bunch%s",
                  result_.line.support, static_cast<double>(result_.image.top_px.x()),
                  static_cast<double>(result_.image.top_px.y()),
                  static_cast<double>(result_.referenceZ_mm), result_.forksInside, result_.forks,
                  notes);
    return {};
}

std::unique_ptr<Profile> makeStemCloseProfile(const ProfileSettings& settings) {
    return std::make_unique<StemCloseProfile>(settings.stemClose);
}

std::string StemCloseProfile::details() const {
    char line[256];
    std::snprintf(line, sizeof line,
                  "    instances: %s (bunch = classes 4+5, bifurcate stem = class 5)\n"
                  "    working range %.0f-%.0f mm, bunch nearest the %s\n",
                  source_.description(), settings_.minDepth_mm, settings_.maxDepth_mm,
                  settings_.centreRule == pipelines::CentreRule::kCentreLine
                      ? "vertical centre line"
                      : "image centre");
    return line;
}

}  // namespace pickline
