#include "tools/handeye/hand_eye_solvers.hpp"

#include <cmath>

#include <opencv2/calib3d.hpp>

#include "tools/handeye/pose_math.hpp"

namespace pickline::handeye {

namespace {

cv::Mat rotationMat(const Eigen::Matrix3d& r) {
    cv::Mat m(3, 3, CV_64F);
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) m.at<double>(i, j) = r(i, j);
    }
    return m;
}

cv::Mat translationMat(const Eigen::Vector3d& t) {
    return (cv::Mat_<double>(3, 1) << t.x(), t.y(), t.z());
}

cv::HandEyeCalibrationMethod openCvMethod(HandEyeMethod m) {
    switch (m) {
        case HandEyeMethod::kTsai:
            return cv::CALIB_HAND_EYE_TSAI;
        case HandEyeMethod::kPark:
            return cv::CALIB_HAND_EYE_PARK;
        case HandEyeMethod::kHoraud:
            return cv::CALIB_HAND_EYE_HORAUD;
        case HandEyeMethod::kAndreff:
            return cv::CALIB_HAND_EYE_ANDREFF;
        case HandEyeMethod::kDaniilidis:
            return cv::CALIB_HAND_EYE_DANIILIDIS;
        case HandEyeMethod::kAverage:
            break;
    }
    return cv::CALIB_HAND_EYE_TSAI;
}

Expected<RigidTransform> openCvHandEye(HandEyeMethod method,
                                       std::span<const RigidTransform> baseFromFlange,
                                       std::span<const RigidTransform> cameraFromBoard) {
    std::vector<cv::Mat> rGripper, tGripper, rTarget, tTarget;
    for (std::size_t i = 0; i < baseFromFlange.size(); ++i) {
        rGripper.push_back(rotationMat(baseFromFlange[i].rotation));
        tGripper.push_back(translationMat(baseFromFlange[i].translation_mm));
        rTarget.push_back(rotationMat(cameraFromBoard[i].rotation));
        tTarget.push_back(translationMat(cameraFromBoard[i].translation_mm));
    }
    cv::Mat r;
    cv::Mat t;
    try {
        cv::calibrateHandEye(rGripper, tGripper, rTarget, tTarget, r, t, openCvMethod(method));
    } catch (const cv::Exception& e) {
        return PICKLINE_FAIL(ErrorCode::kInternal, "calibrateHandEye (%s): %s", methodName(method),
                             e.what());
    }
    if (r.rows != 3 || r.cols != 3 || t.total() != 3) {
        return PICKLINE_FAIL(ErrorCode::kInternal, "calibrateHandEye (%s) gave no result",
                             methodName(method));
    }
    RigidTransform out;
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) out.rotation(i, j) = r.at<double>(i, j);
        out.translation_mm[i] = t.at<double>(i);
    }
    if (auto s = out.validate(methodName(method), 1e-4); !s) return std::unexpected(s.error());
    return out;
}

}  // namespace

const char* methodName(HandEyeMethod method) noexcept {
    switch (method) {
        case HandEyeMethod::kTsai:
            return "tsai";
        case HandEyeMethod::kPark:
            return "park";
        case HandEyeMethod::kHoraud:
            return "horaud";
        case HandEyeMethod::kAndreff:
            return "andreff";
        case HandEyeMethod::kDaniilidis:
            return "daniilidis";
        case HandEyeMethod::kAverage:
            return "average";
    }
    return "?";
}

Expected<HandEyeMethod> parseMethod(const std::string& name) {
    for (HandEyeMethod m : kAllMethods) {
        if (name == methodName(m)) return m;
    }
    return PICKLINE_FAIL(
        ErrorCode::kInvalidArgument,
        "method '%s' unknown: tsai, park, horaud, andreff, daniilidis or average (eq. 3)",
        name.c_str());
}

Expected<RigidTransform> calibrateHandEye(HandEyeMethod method,
                                          std::span<const RigidTransform> baseFromFlange,
                                          std::span<const RigidTransform> cameraFromBoard,
                                          const std::optional<RigidTransform>& baseFromBoard) {
    if (baseFromFlange.size() != cameraFromBoard.size()) {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument, "%zu flange poses for %zu board poses",
                             baseFromFlange.size(), cameraFromBoard.size());
    }
    if (baseFromFlange.size() < kMinPoses) {
        return PICKLINE_FAIL(
            ErrorCode::kInvalidArgument,
            "%zu calibration views: hand-eye calibration needs at least %zu robot poses "
            "(the paper used 15)",
            baseFromFlange.size(), kMinPoses);
    }
    if (method != HandEyeMethod::kAverage)
        return openCvHandEye(method, baseFromFlange, cameraFromBoard);
    if (!baseFromBoard) {
        return PICKLINE_FAIL(
            ErrorCode::kInvalidArgument,
            "the averaging method (eq. 3) needs the board's pose in the robot base: "
            "base_from_board in [board] of views.toml");
    }
    std::vector<RigidTransform> each;
    for (std::size_t i = 0; i < baseFromFlange.size(); ++i) {
        each.push_back(baseFromFlange[i]
                           .inverse()
                           .compose(*baseFromBoard)
                           .compose(cameraFromBoard[i].inverse()));
    }
    return meanTransform(each);
}

}  // namespace pickline::handeye
