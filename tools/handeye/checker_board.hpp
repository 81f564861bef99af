// The calibration checkerboard and its rendering through a pinhole camera.
//
// Board frame (OpenCV's): seen from the printed side, origin at the first inner corner, x along a
// row of inner corners, y down the columns, z into the board, away from the viewer. Inner corner
// (c, r) is at (c * square_mm, r * square_mm, 0); the squares run one further on every side, the
// one outside corner 0 (square (0, 0)) is black and a square (a, b) is black when a + b is even, so
// with an odd+even corner count the far outside square is white and a detector can tell the board's
// two 180-degree orientations apart. A white margin of `margin_squares` surrounds the squares, as
// findChessboardCorners needs.
#pragma once

#include <cstdint>
#include <vector>

#include "algorithms/core/camera_model.hpp"
#include "algorithms/core/error.hpp"
#include "algorithms/core/random.hpp"
#include "algorithms/core/rigid_transform.hpp"
#include "tools/scenegen/scene_params.hpp"

namespace pickline::handeye {

struct CheckerBoard {
    int cols = 11;            // inner corners per row; 11 x 8 = the paper's 88 corners (Sec. 3.1)
    int rows = 8;             // inner corners per column
    double square_mm = 20.0;  // the paper does not give it; 20 mm: 8.5 IR pixels at 1 m, and the
                              // whole board in the colour image at 400 mm
    double margin_squares = 1.0;

    int cornerCount() const noexcept { return cols * rows; }
    Eigen::Vector3d corner(int index) const noexcept {
        return {static_cast<double>(index % cols) * square_mm,
                static_cast<double>(index / cols) * square_mm, 0.0};
    }
    Eigen::Vector3d centre() const noexcept {
        return {0.5 * static_cast<double>(cols - 1) * square_mm,
                0.5 * static_cast<double>(rows - 1) * square_mm, 0.0};
    }
    // Whether (x, y) on the board plane lies on the board, margin included.
    bool contains(double x_mm, double y_mm) const noexcept;
    // Reflectance at (x, y) on the board: true for black.
    bool isBlack(double x_mm, double y_mm) const noexcept;
    // The board's outline (margin included), for visibility checks.
    std::vector<Eigen::Vector3d> outline() const;

    // Sizes from 2 x 3 to 40 x 40 corners, an odd+even count (see above), squares 1-500 mm.
    Status validate() const noexcept;
};

struct RenderParams {
    int supersample = 4;      // samples per pixel side (box filter over the pixel)
    double imageNoise = 2.0;  // sigma of per-pixel noise, grey levels
    std::uint8_t black = 30;  // grey levels of the print and of what lies behind the board
    std::uint8_t white = 220;
    std::uint8_t background = 100;
};

// Renders the board seen from `cameraFromBoard` into an 8-bit grey image at the camera's size.
std::vector<std::uint8_t> renderBoard(const CheckerBoard& board, const CameraModel& camera,
                                      const RigidTransform& cameraFromBoard,
                                      const RenderParams& params, Random& random);

// The board's depth along the camera's z at each pixel centre, plus the scene generator's depth
// noise for `noise` in overcast light (depthNoiseSigma_mm; none when null), rounded to whole
// millimetres; 0 off the board (no depth).
std::vector<std::uint16_t> renderBoardDepth(const CheckerBoard& board, const CameraModel& camera,
                                            const RigidTransform& cameraFromBoard,
                                            const scenegen::FaultParams* noise, Random& random);

}  // namespace pickline::handeye
