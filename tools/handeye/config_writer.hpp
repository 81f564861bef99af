// Writes the calibrated transform into a pickline configuration: the [hand_eye] keys to, qw, qx,
// qy, qz, x_mm, y_mm, z_mm (docs/configuration.md), and nothing else. Each key's value is replaced
// in place, its comment and the line's layout kept; a key the section lacks is added after its last
// key; a file without [hand_eye] gets the section appended. Every other byte stays as it was.
#pragma once

#include <string>
#include <string_view>

#include "algorithms/core/error.hpp"
#include "tools/handeye/pose_math.hpp"

namespace pickline::handeye {

// The section as it would be pasted: `to = "flange"` and the transform mapping camera (depth
// camera frame) points into the flange frame.
std::string handEyeBlock(const QuaternionPose& flangeFromCamera);

// `text` with the [hand_eye] keys set; fails on a [hand_eye] header that appears twice, or a
// key of the section given twice, as the configuration parser would.
Expected<std::string> rewriteHandEye(std::string_view text, const QuaternionPose& flangeFromCamera);

// Reads `path`, rewrites it, and replaces the file (written beside it, then renamed).
Status rewriteHandEyeFile(const std::string& path, const QuaternionPose& flangeFromCamera);

}  // namespace pickline::handeye
