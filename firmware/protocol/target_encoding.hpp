// pickline's targets as wire messages: millimetres to 0.1 mm integers (saturating, flagged),
// unit vectors to 1e-4, confidences to 0..255, optionally moved into the robot base frame.
#pragma once

#include <cstdint>

#include "algorithms/core/rigid_transform.hpp"
#include "algorithms/core/targets.hpp"
#include "firmware/protocol/pickline_protocol.h"

namespace pickline {

// 0.1 mm units, rounded half away from zero; out-of-range values clip and set *saturated.
std::int16_t toDecimillimetres(float value_mm, bool* saturated) noexcept;
// A unit vector component (|v| <= 1) in 1e-4 units.
std::int16_t toUnit1e4(float component) noexcept;
std::uint8_t toConfidence255(float confidence) noexcept;

// `baseFromCamera` null: the message is in the camera frame (PL_REF_CAMERA).
pl_message encodeLine(const PickingLine& line, std::uint32_t frameId, std::uint8_t index,
                      const RigidTransform* baseFromCamera) noexcept;
pl_message encodeFruit(const FruitPose& fruit, std::uint32_t frameId, std::uint8_t index,
                       const RigidTransform* baseFromCamera) noexcept;
// A survey bunch: boxes and approach in the camera frame, the approach also in the robot frame
// (bunch.approachRobot_mm; PL_BUNCH_NO_BASE when !bunch.hasRobotFrame). surveyId: the SURVEY
// that asked for this frame, 0 for none.
pl_message encodeBunch(const BunchTarget& bunch, std::uint32_t frameId, std::uint8_t index,
                       std::uint16_t surveyId) noexcept;

float fromDecimillimetres(std::int16_t v) noexcept;
float fromUnit1e4(std::int16_t v) noexcept;

}  // namespace pickline
