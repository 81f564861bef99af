#include "tools/handeye/board_detection.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace pickline::handeye {

namespace {

cv::Mat cameraMatrix(const CameraModel& camera) {
    const Intrinsics& k = camera.intrinsics;
    return (cv::Mat_<double>(3, 3) << k.fx, 0.0, k.cx, 0.0, k.fy, k.cy, 0.0, 0.0, 1.0);
}

cv::Mat distortionVector(const CameraModel& camera) {
    const auto& d = camera.intrinsics.distortion;
    return (cv::Mat_<double>(1, 5) << d[0], d[1], d[2], d[3], d[4]);
}

// Mean grey level in a small square around `p` (clipped to the image).
double meanAround(const cv::Mat& image, cv::Point2d p, int half) {
    const int x0 = std::clamp(static_cast<int>(std::lround(p.x)) - half, 0, image.cols - 1);
    const int y0 = std::clamp(static_cast<int>(std::lround(p.y)) - half, 0, image.rows - 1);
    const int x1 = std::clamp(static_cast<int>(std::lround(p.x)) + half, 0, image.cols - 1);
    const int y1 = std::clamp(static_cast<int>(std::lround(p.y)) + half, 0, image.rows - 1);
    return cv::mean(image(cv::Rect(x0, y0, x1 - x0 + 1, y1 - y0 + 1)))[0];
}

// True when corners[0] sits at the board's corner 0: the outside square diagonal to it is black,
// while the square beside it along the first row is white.
bool startsAtCornerZero(const cv::Mat& image, const std::vector<cv::Point2d>& c, int cols,
                        int half) {
    const cv::Point2d along = c[1] - c[0];
    const cv::Point2d down = c[static_cast<std::size_t>(cols)] - c[0];
    const double outside = meanAround(image, c[0] - 0.5 * along - 0.5 * down, half);
    const double beside = meanAround(image, c[0] + 0.5 * along - 0.5 * down, half);
    return outside < beside;
}

}  // namespace

Expected<std::vector<cv::Point2d>> detectBoardCorners(const cv::Mat& image,
                                                      const CheckerBoard& board,
                                                      const std::string& what) {
    if (image.empty() || image.type() != CV_8UC1) {
        return PICKLINE_FAIL(ErrorCode::kFormat, "%s: an 8-bit grey image is needed", what.c_str());
    }
    const cv::Size pattern(board.cols, board.rows);
    std::vector<cv::Point2f> found;
    bool ok = false;
    try {
        ok = cv::findChessboardCorners(image, pattern, found,
                                       cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE);
    } catch (const cv::Exception& e) {
        return PICKLINE_FAIL(ErrorCode::kInternal, "%s: findChessboardCorners: %s", what.c_str(),
                             e.what());
    }
    if (!ok || found.size() != static_cast<std::size_t>(board.cornerCount())) {
        return PICKLINE_FAIL(ErrorCode::kNotFound,
                             "%s: board of %d x %d inner corners not found in the %dx%d image",
                             what.c_str(), board.cols, board.rows, image.cols, image.rows);
    }
    // Refinement window: under half the smallest corner spacing, so it never reaches the next
    // corner.
    double spacing = 1e9;
    for (int r = 0; r < board.rows; ++r) {
        for (int c = 0; c + 1 < board.cols; ++c) {
            const std::size_t i = static_cast<std::size_t>(r * board.cols + c);
            spacing = std::min(spacing, static_cast<double>(cv::norm(found[i + 1] - found[i])));
        }
    }
    const int half = std::clamp(static_cast<int>(spacing * 0.4), 2, 11);
    try {
        cv::cornerSubPix(
            image, found, cv::Size(half, half), cv::Size(-1, -1),
            cv::TermCriteria(cv::TermCriteria::EPS | cv::TermCriteria::COUNT, 100, 1e-4));
    } catch (const cv::Exception& e) {
        return PICKLINE_FAIL(ErrorCode::kInternal, "%s: cornerSubPix: %s", what.c_str(), e.what());
    }
    std::vector<cv::Point2d> corners(found.begin(), found.end());
    // Seen from the printed side, x (along a row) turns to y (down the columns) clockwise in the
    // image (image y points down); counter-clockwise is the mirror image: reverse every row.
    const cv::Point2d along = corners[1] - corners[0];
    const cv::Point2d down = corners[static_cast<std::size_t>(board.cols)] - corners[0];
    if (along.x * down.y - along.y * down.x < 0.0) {
        for (int r = 0; r < board.rows; ++r) {
            const auto first = corners.begin() + static_cast<std::ptrdiff_t>(r * board.cols);
            std::reverse(first, first + board.cols);
        }
    }
    if (!startsAtCornerZero(image, corners, board.cols, std::max(1, half / 2))) {
        std::reverse(corners.begin(), corners.end());
        if (!startsAtCornerZero(image, corners, board.cols, std::max(1, half / 2))) {
            return PICKLINE_FAIL(
                ErrorCode::kFormat,
                "%s: the board's first corner cannot be told from its last (no dark "
                "square outside either): is it the %d x %d board of views.toml?",
                what.c_str(), board.cols, board.rows);
        }
    }
    return corners;
}

Expected<BoardPose> solveBoardPose(const std::vector<cv::Point2d>& corners,
                                   const CheckerBoard& board, const CameraModel& camera,
                                   const std::string& what) {
    if (corners.size() != static_cast<std::size_t>(board.cornerCount())) {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument, "%s: %zu corners for a board of %d",
                             what.c_str(), corners.size(), board.cornerCount());
    }
    std::vector<cv::Point3d> object;
    for (int i = 0; i < board.cornerCount(); ++i) {
        const Eigen::Vector3d p = board.corner(i);
        object.emplace_back(p.x(), p.y(), p.z());
    }
    cv::Mat rvec;
    cv::Mat tvec;
    const cv::Mat k = cameraMatrix(camera);
    const cv::Mat d = distortionVector(camera);
    try {
        if (!cv::solvePnP(object, corners, k, d, rvec, tvec, false, cv::SOLVEPNP_ITERATIVE)) {
            return PICKLINE_FAIL(ErrorCode::kInternal, "%s: solvePnP found no pose", what.c_str());
        }
    } catch (const cv::Exception& e) {
        return PICKLINE_FAIL(ErrorCode::kInternal, "%s: solvePnP: %s", what.c_str(), e.what());
    }
    cv::Mat r;
    cv::Rodrigues(rvec, r);
    BoardPose pose;
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) pose.cameraFromBoard.rotation(i, j) = r.at<double>(i, j);
        pose.cameraFromBoard.translation_mm[i] = tvec.at<double>(i);
    }
    const std::vector<cv::Point2d> back = projectBoardCorners(board, camera, pose.cameraFromBoard);
    double sum = 0.0;
    for (std::size_t i = 0; i < corners.size(); ++i) {
        const cv::Point2d e = back[i] - corners[i];
        sum += e.dot(e);
    }
    pose.reprojectionRms_px = std::sqrt(sum / static_cast<double>(corners.size()));
    return pose;
}

std::vector<cv::Point2d> projectBoardCorners(const CheckerBoard& board, const CameraModel& camera,
                                             const RigidTransform& cameraFromBoard) {
    std::vector<cv::Point2d> out;
    for (int i = 0; i < board.cornerCount(); ++i) {
        Eigen::Vector2d px(0.0, 0.0);
        camera.project(cameraFromBoard.apply(board.corner(i)), px);
        out.emplace_back(px.x(), px.y());
    }
    return out;
}

}  // namespace pickline::handeye
