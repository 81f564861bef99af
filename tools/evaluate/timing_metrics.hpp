// Per-stage timing: from the targets lines' stage_us (every frame that has it), and optionally
// the firmware's own profile JSON ({"stages": {name: {count, min_us, median_us, p99_us, max_us}},
// "frames": {captured, processed, errors, dropped}}). Tool code: may allocate.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "algorithms/core/error.hpp"
#include "tools/evaluate/statistics.hpp"
#include "tools/evaluate/targets_file.hpp"

namespace pickline {

struct StageTiming {
    std::string name;
    Summary us;  // min, median, p99, max are the figures reported
};

struct TimingReport {
    std::vector<StageTiming> stages;  // by stage name in order of first appearance; "total" last
};

// The per-frame total is the sum of that frame's stages, reported as stage "total".
TimingReport timingFromTargets(const std::vector<TargetsFrame>& frames);

struct ProfileStage {
    std::string name;
    std::int64_t count = 0;
    double min_us = 0.0;
    double median_us = 0.0;
    double p99_us = 0.0;
    double max_us = 0.0;
};

struct FirmwareProfile {
    std::vector<ProfileStage> stages;  // sorted by name
    std::int64_t captured = 0;
    std::int64_t processed = 0;
    std::int64_t errors = 0;
    std::int64_t dropped = 0;
};

Expected<FirmwareProfile> parseProfile(const std::string& text, const std::string& what);
Expected<FirmwareProfile> readProfileFile(const std::string& path);

}  // namespace pickline
