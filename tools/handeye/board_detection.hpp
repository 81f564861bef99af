// The board in one image: its inner corners (findChessboardCorners, refined by cornerSubPix) in the
// board's own order, and the board's pose in the camera frame (solvePnP).
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "algorithms/core/camera_model.hpp"
#include "algorithms/core/error.hpp"
#include "algorithms/core/rigid_transform.hpp"
#include "tools/handeye/checker_board.hpp"

namespace pickline::handeye {

// Corners of `board` in the 8-bit grey `image`, in the board's order (checker_board.hpp). The
// detector may hand them over mirrored (a planar pattern fits a pose seen from behind just as
// well) or from the far end: rows are put back so that x turns to y clockwise in the image, as the
// printed side shows them, and the colour of the outside square next to the first corner tells
// which end is corner 0. Fails, naming `what`, when the board is not found.
Expected<std::vector<cv::Point2d>> detectBoardCorners(const cv::Mat& image,
                                                      const CheckerBoard& board,
                                                      const std::string& what);

struct BoardPose {
    RigidTransform cameraFromBoard;
    double reprojectionRms_px = 0.0;
};

// The board's pose from its corners (solvePnP, iterative, from the planar homography).
Expected<BoardPose> solveBoardPose(const std::vector<cv::Point2d>& corners,
                                   const CheckerBoard& board, const CameraModel& camera,
                                   const std::string& what);

// The corners' exact projection: for tests and for checking a pose.
std::vector<cv::Point2d> projectBoardCorners(const CheckerBoard& board, const CameraModel& camera,
                                             const RigidTransform& cameraFromBoard);

}  // namespace pickline::handeye
