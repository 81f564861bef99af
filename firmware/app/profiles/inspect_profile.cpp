#include "firmware/app/profiles/inspect_profile.hpp"
#include "firmware/app/profile_settings.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include "firmware/app/text_buffer.hpp"

namespace pickline {

std::unique_ptr<Profile> makeInspectProfile(const ProfileSettings&) { return std::make_unique<InspectProfile>(); }

Status InspectProfile::configure(const Config& config, const Calibration& calibration, Arena& arena) {
    const double lo_mm = config.registration.minDepth_mm;
    const double hi_mm = config.registration.maxDepth_mm;
    depthUnit_mm_ = calibration.depth.depthUnit_mm;
    if (!(lo_mm >= 0.0 && hi_mm > lo_mm) || !(depthUnit_mm_ > 0.0)) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange,
                             "inspect: working range %g-%g mm with depth unit %g mm is empty", lo_mm,
                             hi_mm, depthUnit_mm_);
    }
    // Depth counts d with lo <= d * unit <= hi; 0 means "no depth" and is never in range.
    const double lo = std::max(1.0, std::ceil(lo_mm / depthUnit_mm_));
    const double hi = std::min(65535.0, std::floor(hi_mm / depthUnit_mm_));
    if (hi < lo) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange,
                             "inspect: working range %g-%g mm holds no 16-bit depth count of %g mm",
                             lo_mm, hi_mm, depthUnit_mm_);
    }
    rawLo_ = static_cast<std::uint32_t>(lo);
    rawHi_ = static_cast<std::uint32_t>(hi);
    auto histogram = arena.allocate<std::uint32_t>(rawHi_ - rawLo_ + 1, "inspect.depth_histogram");
    if (!histogram) return std::unexpected(histogram.error());
    histogram_ = *histogram;
    depthWidth_ = calibration.depth.intrinsics.width;
    depthHeight_ = calibration.depth.intrinsics.height;
    colourWidth_ = calibration.colour.intrinsics.width;
    colourHeight_ = calibration.colour.intrinsics.height;
    stats_ = InspectStats{};
    return {};
}

void InspectProfile::depthStats(ConstDepthView depth) noexcept {
    std::fill(histogram_.begin(), histogram_.end(), 0u);
    std::uint64_t valid = 0;
    std::uint64_t inRange = 0;
    const std::uint32_t span = rawHi_ - rawLo_;
    for (int y = 0; y < depth.height(); ++y) {
        const std::uint16_t* row = depth.row(y);
        for (int x = 0; x < depth.width(); ++x) {
            const std::uint32_t d = row[x];
            valid += d != 0;
            // One unsigned compare covers both ends of the range (d < rawLo_ wraps around).
            const std::uint32_t bin = d - rawLo_;
            if (bin <= span) {
                ++histogram_[bin];
                ++inRange;
            }
        }
    }
    stats_.depthPixels = depth.pixelCount();
    stats_.validPixels = valid;
    stats_.inRangePixels = inRange;
    stats_.min_mm = stats_.median_mm = stats_.max_mm = 0.0;
    if (inRange == 0) return;
    const std::uint64_t medianRank = (inRange + 1) / 2;
    std::uint64_t seen = 0;
    bool haveMin = false;
    bool haveMedian = false;
    for (std::uint32_t b = 0; b <= span; ++b) {
        if (histogram_[b] == 0) continue;
        const double mm = static_cast<double>(rawLo_ + b) * depthUnit_mm_;
        if (!haveMin) {
            stats_.min_mm = mm;
            haveMin = true;
        }
        seen += histogram_[b];
        if (!haveMedian && seen >= medianRank) {
            stats_.median_mm = mm;
            haveMedian = true;
        }
        stats_.max_mm = mm;
    }
}

void InspectProfile::labelStats(ConstLabelView labels) noexcept {
    std::uint64_t counts[256] = {};
    for (int y = 0; y < labels.height(); ++y) {
        const std::uint8_t* row = labels.row(y);
        for (int x = 0; x < labels.width(); ++x) ++counts[row[x]];
    }
    for (auto& c : stats_.labelCounts) c = 0;
    for (int v = 0; v < 256; ++v) {
        stats_.labelCounts[v < kLabelCount ? v : kLabelCount] += counts[v];
    }
    stats_.labelPixels = labels.pixelCount();
}

void InspectProfile::summarise(FrameTargets& targets) const noexcept {
    TextBuffer out(targets.summary, sizeof targets.summary);
    const auto percent = [](std::uint64_t part, std::uint64_t whole) {
        return whole == 0 ? 0.0 : 100.0 * static_cast<double>(part) / static_cast<double>(whole);
    };
    out.append("depth valid %.1f%% in range %.1f%%", percent(stats_.validPixels, stats_.depthPixels),
               percent(stats_.inRangePixels, stats_.depthPixels));
    if (stats_.inRangePixels > 0) {
        out.append(" min/median/max %.0f/%.0f/%.0f mm", stats_.min_mm, stats_.median_mm, stats_.max_mm);
    }
    if (stats_.labelPixels == 0) return;
    out.append(" | labels");
    for (int v = 0; v <= kLabelCount; ++v) {
        if (stats_.labelCounts[v] == 0) continue;
        out.append(" %s %.1f%%", v < kLabelCount ? labelName(static_cast<std::uint8_t>(v)) : "other",
                   percent(stats_.labelCounts[v], stats_.labelPixels));
    }
}

Status InspectProfile::process(const RgbdFrame& frame, ConstLabelView labels, FrameTargets& targets,
                               StageTimer& timer) noexcept {
    PICKLINE_TRY(checkSize(frame.depth, depthWidth_, depthHeight_, "depth frame"));
    if (!labels.empty()) {
        PICKLINE_TRY(checkSize(labels, colourWidth_, colourHeight_, "label map"));
    }
    timer.begin("depth_stats");
    depthStats(frame.depth);
    timer.end();
    stats_.labelPixels = 0;
    if (!labels.empty()) {
        timer.begin("label_histogram");
        labelStats(labels);
        timer.end();
    }
    summarise(targets);
    return {};
}

}  // namespace pickline
