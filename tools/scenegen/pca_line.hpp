// The principal line of a set of 3D points (litchi paper Sec. II-B-4: the picking line is the PCA
// line of a branch's points), clipped to the extent of the points along it. The principal axis comes
// from power iteration on the 3x3 covariance with a fixed number of steps: arithmetic only.
#pragma once

#include <vector>

#include "tools/scenegen/vec3.hpp"

namespace pickline::scenegen {

struct Line3 {
    Vec3 p0_mm;  // the upper end (smaller y)
    Vec3 p1_mm;
};

// Needs at least one point; a single point gives a zero-length line.
Line3 pcaLine(const std::vector<Vec3>& points);

}  // namespace pickline::scenegen
