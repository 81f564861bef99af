// The camera source the configuration names ([camera] source = replay | v4l2 | libcamera), built
// and checked at start-up; configure() is left to the frame loop. Start-up code: reads files,
// allocates, may fail with a message naming the key or file to fix.
#pragma once

#include <memory>

#include "algorithms/core/error.hpp"
#include "drivers/camera/camera_source.hpp"
#include "firmware/config/config.hpp"

namespace pickline {

// v4l2 reads camera.calibration_file (replay calibration.json format); libcamera reads it when
// set. libcamera in a pickline built without it is an error saying so.
Expected<std::unique_ptr<CameraSource>> makeCameraSource(const Config& config);

// True when this pickline has the libcamera source.
bool libcameraBuiltIn() noexcept;

}  // namespace pickline
