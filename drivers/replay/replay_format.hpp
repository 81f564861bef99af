// Reading and writing the replay folder's metadata: manifest.json and calibration.json
// (../shared/REPLAY-FORMAT.md, version 1). Start-up and tool code: may allocate.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "algorithms/core/error.hpp"
#include "drivers/camera/calibration.hpp"

namespace pickline {

struct ReplayFrameEntry {
    int index = 0;
    std::int64_t t_us = 0;          // capture time from the first frame
    std::string colour;             // paths relative to the folder
    std::string depth;
    std::string labels;             // empty when the frame has no truth
    std::string instances;
    std::string truth;
};

struct ReplayManifest {
    int version = 1;
    std::string crop;               // litchi, guava, citrus
    std::string sensor;             // kinect-v2, d435i, or a user's own name
    std::string view;               // canopy, far, close
    std::string generator;
    std::string calibration = "calibration.json";
    std::vector<ReplayFrameEntry> frames;
};

// The format version this pickline reads and writes; a manifest with a newer one is refused.
inline constexpr int kReplayFormatVersion = 1;

// `dir`/manifest.json. Every required key is checked; an unknown format or a newer version is a
// clear error; frames must have strictly increasing t_us and distinct indices.
Expected<ReplayManifest> readManifest(const std::string& dir);
Expected<Calibration> readCalibration(const std::string& path);

// Writers for tools (scene generator). Deterministic text: fixed key order, round-trip doubles.
// writeManifest writes `dir`/manifest.json with version kReplayFormatVersion; truth keys of a
// frame are written only when non-empty. Both check what they write as the readers would.
Status writeManifest(const std::string& dir, const ReplayManifest& manifest);
Status writeCalibration(const std::string& path, const Calibration& calibration);

}  // namespace pickline
