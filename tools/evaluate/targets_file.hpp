// The firmware's targets file (REPLAY-FORMAT.md, "Targets"): one JSON object per line, per frame.
// The reader checks every key it uses; errors name the file, the line number and the key.
// Tool code: may allocate.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "algorithms/core/error.hpp"

namespace pickline {

// Depth camera frame, millimetres.
struct PredictedLine {
    std::int64_t id = 0;
    Eigen::Vector3d p0_mm = Eigen::Vector3d::Zero();
    Eigen::Vector3d p1_mm = Eigen::Vector3d::Zero();
    std::optional<Eigen::Vector3d> pickingPoint_mm;
    std::optional<Eigen::Vector3d> direction;
    std::optional<double> confidence;
};

struct PredictedFruit {
    std::int64_t id = 0;
    Eigen::Vector3d centre_mm = Eigen::Vector3d::Zero();
    std::optional<double> radius_mm;
    std::optional<Eigen::Vector3d> pose;
    std::optional<std::int64_t> branch;
    std::optional<double> confidence;
};

struct PredictedBunch {
    std::int64_t id = 0;
    Eigen::Vector3d boxMin_mm = Eigen::Vector3d::Zero();
    Eigen::Vector3d boxMax_mm = Eigen::Vector3d::Zero();
    std::optional<std::int64_t> fruitCount;
    std::optional<std::int64_t> order;
    std::optional<Eigen::Vector3d> approach_mm;
};

struct TargetsFrame {
    int lineNumber = 0;  // 1-based line of the targets file, for messages
    std::int64_t frame = 0;
    std::int64_t t_us = 0;
    std::string profile;
    bool ok = true;      // "status": "ok"; false for "error"
    std::string error;   // the firmware's message when !ok
    std::vector<PredictedLine> lines;
    std::vector<PredictedFruit> fruits;
    std::vector<PredictedBunch> bunches;
    std::vector<std::pair<std::string, double>> stage_us;  // sorted by stage name
};

// Parses one line; `what` is "FILE:LINE" in errors.
Expected<TargetsFrame> parseTargetsLine(const std::string& text, const std::string& what);
// Every non-blank line of the file, in order. Two lines for the same frame are an error.
Expected<std::vector<TargetsFrame>> readTargetsFile(const std::string& path);
Expected<std::vector<TargetsFrame>> parseTargetsText(const std::string& text,
                                                     const std::string& fileName);

}  // namespace pickline
