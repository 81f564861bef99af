// A replay folder's ground truth, as the evaluator and the overlay use it: the manifest and
// calibration (drivers/replay) and every frame's truth.json. Tool code: may allocate.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "algorithms/core/error.hpp"
#include "drivers/replay/replay_format.hpp"
#include "tools/evaluate/truth.hpp"

namespace pickline {

struct DatasetFrame {
    std::int64_t index = 0;
    std::string colour;               // paths relative to the folder, as in the manifest
    std::string labels;               // empty without truth labels
    std::optional<TruthFrame> truth;  // empty for a frame without truth.json
};

struct Dataset {
    std::string dir;
    ReplayManifest manifest;
    std::vector<DatasetFrame> frames;  // manifest order

    const DatasetFrame* find(std::int64_t index) const;
    std::string path(const std::string& relative) const { return dir + "/" + relative; }
};

// Reads `dir`/manifest.json and each frame's truth.json; a truth file whose "frame" differs
// from the manifest's index is an error naming both.
Expected<Dataset> loadDataset(const std::string& dir);

}  // namespace pickline
