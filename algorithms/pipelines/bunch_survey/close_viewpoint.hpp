// The close-range viewpoint of a bunch (litchi long/close paper Sec. 3.3.3): the camera
// `standoff_mm` (100 mm) in front of the bunch's smallest enclosing box, toward the camera, and
// level with the box's top surface, so that the fruit-bearing stem is in the upper part of the
// close shot with some fruits below it. In the survey camera's frame (x right, y down, z forward):
//   x = the box's centre x, y = its top (min y), z = its front face (min z) - standoff_mm,
// and the camera keeps the survey's orientation. Sec. 3.2.2 condition (3): the bunch centre must be
// within the camera's working range, so z is clamped to keep the depth from the viewpoint to the
// box centre inside [minCentreDepth_mm, maxCentreDepth_mm] (the clamp is reported).
//
// In the robot frame through robotFromCamera ([hand_eye] of the configuration: base, or the flange
// at the survey pose for an eye-in-hand camera).
#pragma once

#include <Eigen/Core>

#include "algorithms/core/error.hpp"
#include "algorithms/core/rigid_transform.hpp"
#include "algorithms/pipelines/bunch_survey/bunch_boxes.hpp"

namespace pickline::pipelines {

struct ViewpointParams {
    float standoff_mm = 100.0f;          // litchi long/close paper Sec. 3.3.3: 100 mm from the box
    // Depth of the bunch centre from the viewpoint: the paper asks for the D435i's operating range
    // without figures. 100-400 mm: the standoff itself up to a box 600 mm deep. Pipeline choice.
    float minCentreDepth_mm = 100.0f;
    float maxCentreDepth_mm = 400.0f;

    Status validate() const noexcept;
};

struct CloseViewpoint {
    Eigen::Vector3f camera_mm = Eigen::Vector3f::Zero();  // survey camera frame
    Eigen::Vector3f robot_mm = Eigen::Vector3f::Zero();   // robotFromCamera applied
    bool clamped = false;                                 // the working range moved it
};

CloseViewpoint closeViewpoint(const BunchBox& box, const ViewpointParams& params,
                              const RigidTransform& robotFromCamera) noexcept;

}  // namespace pickline::pipelines
