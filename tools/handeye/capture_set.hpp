// The capture folder: what the hand-eye calibration reads, written by `pickline-handeye simulate`
// and by a crew's own capture script alike (tools/handeye/README.md has the format).
//
//   DIR/views.toml   board, cameras, the colour-to-IR offset (eq. 4), optionally the board's pose
//   in
//                    the robot base (eq. 3), and one [[view]] per robot pose: its images and the
//                    flange pose the robot reported
//   DIR/ir/*.png     calibration views: 8-bit grey images of the left IR camera
//   DIR/colour/*.png check views (Table 1): 8-bit grey images of the colour camera ...
//   DIR/depth/*.png  ... and 16-bit depth aligned to them, in depth units (normally mm), 0 = none
//   DIR/truth.toml   simulation only: the transform the views were made with
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "algorithms/core/camera_model.hpp"
#include "algorithms/core/error.hpp"
#include "algorithms/core/rigid_transform.hpp"
#include "tools/handeye/checker_board.hpp"

namespace pickline::handeye {

struct CaptureView {
    std::string ir;        // calibration view: image path relative to the folder; empty: none
    std::string colour;    // check view: grey image of the colour camera; empty: none
    std::string depth;     // check view: depth aligned to `colour`
    double band_mm = 0.0;  // check view: capturing distance it belongs to (Table 1 column)
    RigidTransform baseFromFlange;  // the robot's flange pose at this view
};

struct CaptureSet {
    CheckerBoard board;
    CameraModel irCamera;                         // the camera of the calibration views
    std::optional<CameraModel> colourCamera;      // needed by check views
    std::optional<RigidTransform> irFromColour;   // eq. 4; needed by check views
    std::optional<RigidTransform> baseFromBoard;  // measured board pose; needed by eq. 3 only
    std::vector<CaptureView> views;

    bool isCalibrationView(const CaptureView& v) const noexcept { return !v.ir.empty(); }
    bool isCheckView(const CaptureView& v) const noexcept { return !v.colour.empty(); }
};

// What a simulated set was made with.
struct CaptureTruth {
    std::uint64_t seed = 0;
    RigidTransform flangeFromIr;
    RigidTransform baseFromBoard;
};

inline constexpr const char* kViewsFile = "views.toml";
inline constexpr const char* kTruthFile = "truth.toml";

// Writes DIR/views.toml (the images are written by their maker).
Status writeCaptureSet(const std::string& folder, const CaptureSet& set);
// Reads and checks DIR/views.toml: every key present and in range, unit quaternions, view images
// named (their existence is checked when they are read), check views only with a colour camera
// and the colour-to-IR offset. Messages name the file and the view.
Expected<CaptureSet> readCaptureSet(const std::string& folder);

Status writeTruth(const std::string& path, const CaptureTruth& truth);
Expected<CaptureTruth> readTruth(const std::string& path);

}  // namespace pickline::handeye
