// Eye-in-hand calibration: the camera-to-flange transform from the robot's flange poses and the
// board's pose seen by the camera at each of them.
//
// Methods: OpenCV's calibrateHandEye with each of its solvers (Tsai-Lenz, Park-Martin, Horaud,
// Andreff, Daniilidis), and the litchi long-close paper's averaging (eq. 3), which needs the
// board's pose in the robot base measured apart (touched up with the tool): every view gives
// flange_from_camera_i = (base_from_flange_i)^-1 * base_from_board * (camera_from_board_i)^-1
// and the estimate is their mean (pose_math.hpp: meanTransform).
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "algorithms/core/error.hpp"
#include "algorithms/core/rigid_transform.hpp"

namespace pickline::handeye {

enum class HandEyeMethod { kTsai, kPark, kHoraud, kAndreff, kDaniilidis, kAverage };

inline constexpr HandEyeMethod kAllMethods[] = {
    HandEyeMethod::kTsai,    HandEyeMethod::kPark,       HandEyeMethod::kHoraud,
    HandEyeMethod::kAndreff, HandEyeMethod::kDaniilidis, HandEyeMethod::kAverage};

const char* methodName(HandEyeMethod method) noexcept;  // "tsai", ..., "average"
Expected<HandEyeMethod> parseMethod(const std::string& name);

inline constexpr std::size_t kMinPoses =
    3;  // two motions with distinct axes, the least that solves

// flange_from_camera by one method. Fails with fewer than kMinPoses views, on mismatched inputs,
// for kAverage without `baseFromBoard`, and when OpenCV's result is not a finite rotation.
Expected<RigidTransform> calibrateHandEye(HandEyeMethod method,
                                          std::span<const RigidTransform> baseFromFlange,
                                          std::span<const RigidTransform> cameraFromBoard,
                                          const std::optional<RigidTransform>& baseFromBoard);

}  // namespace pickline::handeye
