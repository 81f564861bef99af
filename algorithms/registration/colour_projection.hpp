// The colour camera's projection in float32, shared by both registration directions: a point in
// the colour camera frame (mm) to the nearest colour pixel, with Brown-Conrady distortion. Fixed
// arithmetic order and no libm beyond floor, so it is bit-identical on x86_64 and aarch64.
#pragma once

#include <cmath>

#include "algorithms/core/camera_model.hpp"

namespace pickline::registration {

class ColourProjection {
public:
    void configure(const Intrinsics& c) noexcept {
        width_ = c.width;
        height_ = c.height;
        fx_ = static_cast<float>(c.fx);
        fy_ = static_cast<float>(c.fy);
        cx_ = static_cast<float>(c.cx);
        cy_ = static_cast<float>(c.cy);
        k1_ = static_cast<float>(c.distortion[0]);
        k2_ = static_cast<float>(c.distortion[1]);
        p1_ = static_cast<float>(c.distortion[2]);
        p2_ = static_cast<float>(c.distortion[3]);
        k3_ = static_cast<float>(c.distortion[4]);
        distorted_ = c.hasDistortion();
    }

    // The nearest pixel (pixel centres at integer coordinates) of colour-frame point (x, y, z);
    // false when the point is behind the camera or falls outside the image.
    bool nearestPixel(float x, float y, float z, float& u, float& v) const noexcept {
        if (!(z > 0.0f)) return false;
        float nx = x / z;
        float ny = y / z;
        if (distorted_) {
            const float r2 = nx * nx + ny * ny;
            const float radial = 1.0f + r2 * (k1_ + r2 * (k2_ + r2 * k3_));
            const float xd = nx * radial + 2.0f * p1_ * nx * ny + p2_ * (r2 + 2.0f * nx * nx);
            const float yd = ny * radial + p1_ * (r2 + 2.0f * ny * ny) + 2.0f * p2_ * nx * ny;
            nx = xd;
            ny = yd;
        }
        u = std::floor(fx_ * nx + cx_ + 0.5f);
        v = std::floor(fy_ * ny + cy_ + 0.5f);
        return u >= 0.0f && v >= 0.0f && u < static_cast<float>(width_) && v < static_cast<float>(height_);
    }

    float fx() const noexcept { return fx_; }

private:
    int width_ = 0;
    int height_ = 0;
    float fx_ = 0.0f, fy_ = 0.0f, cx_ = 0.0f, cy_ = 0.0f;
    float k1_ = 0.0f, k2_ = 0.0f, p1_ = 0.0f, p2_ = 0.0f, k3_ = 0.0f;
    bool distorted_ = false;
};

}  // namespace pickline::registration
