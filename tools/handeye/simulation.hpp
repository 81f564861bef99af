// Simulated capture sets: checkerboard views from known robot flange poses, as the litchi
// long-close paper collected them (Sec. 2.2 and 3.1), with a known camera-to-flange transform.
//
// The robot base frame has z up; the board lies flat in front of the robot, printed side up (its z
// along the base z, pointing down into the table; Sec. 3.1) and the camera (the D435i's left IR
// imager, pickline's depth camera, with the colour imager beside it as in
// tools/scenegen/sensor_rig.cpp) looks down at it from a height z above the board, tilted and
// turned: the paper's "world coordinates" mode with z held and x, y and the Euler angles changed.
// Calibration views are IR images at heights across the bands; each band of check views holds
// `checkViewsPerBand` colour images with aligned depth at one height. What the robot reports is the
// true flange pose with a random error; the image gets grey-level noise and the depth the scene
// generator's D435i noise.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "algorithms/core/error.hpp"
#include "tools/handeye/capture_set.hpp"
#include "tools/handeye/checker_board.hpp"

namespace pickline::handeye {

struct SimulationParams {
    std::uint64_t seed = 1;
    CheckerBoard board;
    int calibrationViews = 15;   // paper Sec. 2.2: N_p = 15 poses
    int checkViewsPerBand = 15;  // paper Sec. 3.1: 15 poses per capturing distance
    std::vector<double> bands_mm{400.0, 500.0, 600.0, 700.0, 800.0, 900.0, 1000.0};  // Table 1
    double maxTilt_deg = 25.0;      // optical axis off the board normal, at most
    double maxRoll_deg = 30.0;      // turn about the optical axis, at most
    double flangeNoise_mm = 0.1;    // reported flange pose error, sigma per axis
    double flangeNoise_deg = 0.02;  // ... and of its rotation
    double boardTouch_mm = 0.2;     // error of the touched-up board pose (eq. 3 input), per axis
    double boardTouch_deg = 0.05;
    double depthNoiseScale = 1.0;  // times the scene generator's D435i depth noise; 0: none
    RenderParams render;
    bool checkViews = true;  // also write the Table 1 check views

    Status validate() const noexcept;
};

// Renders the views into `folder` (created; ir/, colour/, depth/), writes views.toml and
// truth.toml, and returns the truth.
Expected<CaptureTruth> simulateCaptureSet(const SimulationParams& params,
                                          const std::string& folder);

// The pieces, for tests that skip the images: the cameras and eq. 4 offset of the D435i from the
// scene generator's sensor definition, a seeded camera-to-flange transform and board pose, and a
// camera pose looking at the board from `height_mm` with every board corner inside the image.
struct SimulatedRig {
    CameraModel ir;
    CameraModel colour;
    RigidTransform irFromColour;
    RigidTransform flangeFromIr;
    RigidTransform baseFromBoard;
};
SimulatedRig makeSimulatedRig(std::uint64_t seed);
Expected<RigidTransform> randomBaseFromCamera(const SimulationParams& params,
                                              const RigidTransform& baseFromBoard,
                                              const CameraModel& camera, double height_mm,
                                              Random& random);

}  // namespace pickline::handeye
