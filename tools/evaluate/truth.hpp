// Ground truth of one frame: truth.json of REPLAY-FORMAT.md. The reader treats the file as
// untrusted: every key it uses is checked and every error names the file and the key.
// Tool code: may allocate.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "algorithms/core/error.hpp"

namespace pickline {

// Depth camera frame, millimetres (REPLAY-FORMAT.md).
struct TruthBranch {
    std::int64_t id = 0;
    bool fruitBearing = false;
    Eigen::Vector3d p0_mm = Eigen::Vector3d::Zero();
    Eigen::Vector3d p1_mm = Eigen::Vector3d::Zero();
    std::optional<Eigen::Vector3d> pickingPoint_mm;
    std::int64_t visible_px = 0;  // 0: in the scene but hidden, not expected to be found
    std::vector<std::int64_t> fruits;
};

struct TruthFruit {
    std::int64_t id = 0;
    Eigen::Vector3d centre_mm = Eigen::Vector3d::Zero();
    double radius_mm = 0.0;
    std::optional<std::int64_t> branch;
    std::optional<Eigen::Vector3d> pose;  // unit vector from the mother branch to the centre
    std::int64_t visible_px = 0;
};

struct TruthBunch {
    std::int64_t id = 0;
    Eigen::Vector3d boxMin_mm = Eigen::Vector3d::Zero();
    Eigen::Vector3d boxMax_mm = Eigen::Vector3d::Zero();
    std::vector<std::int64_t> fruits;
    std::optional<Eigen::Vector3d> approach_mm;
};

struct TruthStemBifurcation {
    std::int64_t id = 0;
    Eigen::Vector3d centre_mm = Eigen::Vector3d::Zero();
    std::optional<std::int64_t> bunch;
};

struct TruthFrame {
    std::int64_t frame = 0;
    std::vector<TruthBranch> branches;
    std::vector<TruthFruit> fruits;
    std::vector<TruthBunch> bunches;
    std::vector<TruthStemBifurcation> stemBifurcations;
    int unknownObjects = 0;  // objects of a kind this reader does not score (kept for the report)
};

// Parses the text of a truth.json; `what` names it in errors (normally the file's path).
Expected<TruthFrame> parseTruth(const std::string& text, const std::string& what);
Expected<TruthFrame> readTruthFile(const std::string& path);

}  // namespace pickline
