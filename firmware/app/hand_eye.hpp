// The [hand_eye] transform as a RigidTransform: the camera to the robot's base or flange, from the
// configuration's unit quaternion and translation. Start-up code.
#pragma once

#include "algorithms/core/error.hpp"
#include "algorithms/core/rigid_transform.hpp"
#include "firmware/config/config.hpp"

namespace pickline {

// Identity when hand_eye.to = "none" (no transform configured).
Expected<RigidTransform> handEyeTransform(const HandEyeConfig& handEye) noexcept;

}  // namespace pickline
