// The camera pair of the registration tests: depth 64x48, colour twice as fine with the same field
// of view and no baseline, so depth pixel (u, v) lands on colour pixels 2u..2u+1, 2v..2v+1 (its
// centre on (2u + 1, 2v + 1): centres at integers, 2u + 0.5 rounds up).
#pragma once

#include "algorithms/core/camera_model.hpp"

namespace pickline::registration::twin {

constexpr int kDw = 64, kDh = 48, kCw = 128, kCh = 96;

inline CameraModel depthCamera() {
    CameraModel m;
    m.intrinsics = {kDw, kDh, 60.0, 60.0, 31.5, 23.5, {0, 0, 0, 0, 0}};
    return m;
}

inline CameraModel colourCamera() {
    CameraModel m;
    m.intrinsics = {kCw, kCh, 120.0, 120.0, 63.5, 47.5, {0, 0, 0, 0, 0}};
    return m;
}

}  // namespace pickline::registration::twin
