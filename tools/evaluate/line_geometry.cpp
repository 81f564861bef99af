#include "tools/evaluate/line_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace pickline {
namespace {

double cosineBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    const double norms = a.norm() * b.norm();
    if (!(norms > 0.0)) return 0.0;  // degenerate: callers reject zero vectors at parse time
    return std::clamp(a.dot(b) / norms, -1.0, 1.0);
}

double degrees(double radians) { return radians * (180.0 / std::numbers::pi); }

}  // namespace

double pointSegmentDistance_mm(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                               const Eigen::Vector3d& b) {
    const Eigen::Vector3d ab = b - a;
    const double length2 = ab.squaredNorm();
    if (length2 == 0.0) return (p - a).norm();
    const double t = std::clamp((p - a).dot(ab) / length2, 0.0, 1.0);
    return (p - (a + t * ab)).norm();
}

double segmentDistance_mm(const Eigen::Vector3d& a0, const Eigen::Vector3d& a1,
                          const Eigen::Vector3d& b0, const Eigen::Vector3d& b1) {
    const double sum = pointSegmentDistance_mm(a0, b0, b1) + pointSegmentDistance_mm(a1, b0, b1) +
                       pointSegmentDistance_mm(b0, a0, a1) + pointSegmentDistance_mm(b1, a0, a1);
    return 0.25 * sum;
}

double lineAngle_deg(const Eigen::Vector3d& s1, const Eigen::Vector3d& s2) {
    return degrees(std::acos(std::fabs(cosineBetween(s1, s2))));
}

double vectorAngle_deg(const Eigen::Vector3d& q1, const Eigen::Vector3d& q2) {
    return degrees(std::acos(cosineBetween(q1, q2)));
}

}  // namespace pickline
