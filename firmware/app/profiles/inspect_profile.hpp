// The built-in `inspect` profile: real measurements of every frame while no crop pipeline runs.
// Depth: the fraction of pixels with depth, the fraction inside the working range (litchi paper
// Sec. II-B-1: 550-1200 mm, from the configuration) and min / median / max depth inside it;
// labels (when a label map is given): the share of each class. Produces no targets.
#pragma once

#include <cstdint>
#include <span>

#include "algorithms/core/labels.hpp"
#include "firmware/app/profile.hpp"

namespace pickline {

struct InspectStats {
    std::uint64_t depthPixels = 0;
    std::uint64_t validPixels = 0;    // depth > 0
    std::uint64_t inRangePixels = 0;  // within [minDepth_mm, maxDepth_mm]
    double min_mm = 0.0;              // over in-range pixels; 0 when there are none
    double median_mm = 0.0;           // nearest rank: the ceil(n/2)-th smallest
    double max_mm = 0.0;
    std::uint64_t labelPixels = 0;    // 0: no label map
    std::uint64_t labelCounts[kLabelCount + 1] = {};  // last: values beyond the known classes
};

class InspectProfile final : public Profile {
public:
    const char* name() const noexcept override { return "inspect"; }
    unsigned outputs() const noexcept override { return 0; }
    bool needsLabels() const noexcept override { return false; }
    Status configure(const Config& config, const Calibration& calibration, Arena& arena) override;
    Status process(const RgbdFrame& frame, ConstLabelView labels, FrameTargets& targets,
                   StageTimer& timer) noexcept override;

    // The last processed frame's figures.
    const InspectStats& stats() const noexcept { return stats_; }

private:
    void depthStats(ConstDepthView depth) noexcept;
    void labelStats(ConstLabelView labels) noexcept;
    void summarise(FrameTargets& targets) const noexcept;

    int depthWidth_ = 0;
    int depthHeight_ = 0;
    int colourWidth_ = 0;
    int colourHeight_ = 0;
    double depthUnit_mm_ = 1.0;
    std::uint32_t rawLo_ = 1;  // working range in depth counts, inclusive
    std::uint32_t rawHi_ = 0;
    std::span<std::uint32_t> histogram_;  // one bin per depth count in [rawLo_, rawHi_]
    InspectStats stats_;
};

}  // namespace pickline
