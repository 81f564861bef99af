// The calibrated colour + depth camera pair every camera source reports (replay: calibration.json,
// REPLAY-FORMAT.md; a live camera: its factory or board calibration).
#pragma once

#include "algorithms/core/camera_model.hpp"
#include "algorithms/core/rigid_transform.hpp"

namespace pickline {

struct Calibration {
    CameraModel colour;
    CameraModel depth;              // depthUnit_mm: millimetres per depth count
    RigidTransform colourFromDepth; // p_colour = R * p_depth + t (mm)
};

}  // namespace pickline
