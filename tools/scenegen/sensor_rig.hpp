// The two cameras of an RGB-D sensor: intrinsics of each, the nominal depth-to-colour extrinsics
// written to calibration.json, and the slightly different "true" extrinsics the scene is rendered
// with, so that even a perfect registration sees a real-world misregistration.
#pragma once

#include <cstdint>

#include "algorithms/core/camera_model.hpp"
#include "tools/scenegen/scene_params.hpp"
#include "tools/scenegen/vec3.hpp"

namespace pickline::scenegen {

struct SensorRig {
    CameraModel colour;
    CameraModel depth;
    Pose nominalColourFromDepth;  // what calibration.json says
    Pose trueColourFromDepth;     // what the renderer uses
};

// The sensor's nominal rig at the resolutions in `params` (0 = the sensor's own), with the true
// extrinsics perturbed by the misregistration magnitudes, drawn from `sequenceSeed`.
SensorRig makeSensorRig(const SceneParams& params, std::uint64_t sequenceSeed);

// Rotation by `angle_rad` about the unit `axis` (Rodrigues), with the fixed sin/cos.
Mat3 axisAngle(Vec3 axis, double angle_rad) noexcept;

}  // namespace pickline::scenegen
