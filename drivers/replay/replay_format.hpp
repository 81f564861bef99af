// Reading and writing the replay folder's metadata: manifest.json and calibration.json
// (../shared/REPLAY-FORMAT.md, version 1). Start-up and tool code: may allocate.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "algorithms/core/camera_model.hpp"
#include "algorithms/core/error.hpp"
#include "algorithms/core/rigid_transform.hpp"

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

struct Calibration {
    CameraModel colour;
    CameraModel depth;              // depthUnit_mm from depth.depth_unit_mm
    RigidTransform colourFromDepth; // p_colour = R * p_depth + t
};

// `dir`/manifest.json. Every required key is checked; an unknown format or a newer version is a
// clear error; frames must have strictly increasing t_us and distinct indices.
Expected<ReplayManifest> readManifest(const std::string& dir);
Expected<Calibration> readCalibration(const std::string& path);

Status writeManifest(const std::string& dir, const ReplayManifest& manifest);
Status writeCalibration(const std::string& path, const Calibration& calibration);

}  // namespace pickline
