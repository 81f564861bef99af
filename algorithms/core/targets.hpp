// What pickline hands to the end-effector controller. Camera frame (x right, y down, z forward),
// millimetres, unless a name says otherwise.
#pragma once

#include <cstdint>

#include <Eigen/Core>

namespace pickline {

// One fruit-bearing branch: the 3D line the cutter follows.
struct PickingLine {
    std::int32_t clusterId = -1;
    Eigen::Vector3f p0_mm = Eigen::Vector3f::Zero();  // endpoints: extent of the support along the line
    Eigen::Vector3f p1_mm = Eigen::Vector3f::Zero();
    Eigen::Vector3f pickingPoint_mm = Eigen::Vector3f::Zero();  // where the cut goes
    Eigen::Vector3f direction = Eigen::Vector3f::UnitX();       // unit vector, p0 -> p1
    float confidence = 0.0f;     // 0..1; for PCA lines the first component's contribution ratio
    std::uint32_t support = 0;   // points that support the line
};

enum FruitPoseFlags : std::uint8_t {
    kFruitPoseNone = 0,
    kFruitPoseNoBranch = 1u << 0,  // no mother branch close enough: approach is the viewing ray
    kFruitPoseRadiusEstimated = 1u << 1,
};

// One fruit: where it is, how big, and from which side to approach it.
struct FruitPose {
    std::int32_t id = -1;
    Eigen::Vector3f centre_mm = Eigen::Vector3f::Zero();
    float radius_mm = 0.0f;
    Eigen::Vector3f approach = Eigen::Vector3f::UnitZ();  // unit vector from mother branch to centre
    std::int32_t branchId = -1;                          // -1: none
    float confidence = 0.0f;
    std::uint8_t flags = kFruitPoseNone;
};

// One fruit bunch of the long-range survey: its boxes and the order to visit it in. Camera
// frame throughout, except approachRobot_mm (the [hand_eye] transform applied).
struct BunchTarget {
    std::int32_t id = -1;
    Eigen::Vector3f boxMin_mm = Eigen::Vector3f::Zero();
    Eigen::Vector3f boxMax_mm = Eigen::Vector3f::Zero();
    std::uint32_t fruitCount = 0;
    std::int32_t order = -1;                               // 0 = visit first
    Eigen::Vector3f approach_mm = Eigen::Vector3f::Zero(); // where the arm goes to see it close
    Eigen::Vector3f approachRobot_mm = Eigen::Vector3f::Zero();
    bool hasRobotFrame = false;                            // false: no [hand_eye], approachRobot_mm unset
    Eigen::Vector3f obbCentre_mm = Eigen::Vector3f::Zero();   // PCA-oriented box
    Eigen::Matrix3f obbAxes = Eigen::Matrix3f::Identity();    // columns: unit axes, descending variance
    Eigen::Vector3f obbHalfExtent_mm = Eigen::Vector3f::Zero();
};

}  // namespace pickline
