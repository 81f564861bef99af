// Distances and angles between the 3D lines, segments and vectors the evaluator compares.
// Millimetres in, millimetres or degrees out. Tool code: double precision, libm allowed.
#pragma once

#include <Eigen/Core>

namespace pickline {

// Distance from p to the closed segment [a, b]; a == b gives the distance to that point.
double pointSegmentDistance_mm(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                               const Eigen::Vector3d& b);

// The matching cost of two segments: the mean of the four distances from each endpoint of one
// segment to the other segment. Symmetric; 0 only for the same segment (in either orientation);
// for parallel segments of the same extent offset by h it is h.
double segmentDistance_mm(const Eigen::Vector3d& a0, const Eigen::Vector3d& a1,
                          const Eigen::Vector3d& b0, const Eigen::Vector3d& b1);

// Litchi eq. 7 for undirected lines: the acute angle between the directions, 0..90 degrees.
double lineAngle_deg(const Eigen::Vector3d& s1, const Eigen::Vector3d& s2);

// Guava eq. 6 for directed vectors (poses): 0..180 degrees.
double vectorAngle_deg(const Eigen::Vector3d& q1, const Eigen::Vector3d& q2);

}  // namespace pickline
