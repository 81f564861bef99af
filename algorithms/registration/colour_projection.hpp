// The colour camera's projection in float32, shared by both registration directions: a point in
// the colour camera frame (mm) to the nearest colour pixel, with Brown-Conrady distortion. Fixed
// arithmetic order and no libm beyond floor, so it is bit-identical on x86_64 and aarch64.
#pragma once

#include <cmath>

#include "algorithms/core/camera_model.hpp"

namespace pickline::registration {

class ColourProjection {
public:
    // The camera's coefficients in float, as nearestPixel() uses them (and the vector kernel of
    // DepthRegistration, lane by lane).
    struct Coefficients {
        float fx = 0.0f, fy = 0.0f, cx = 0.0f, cy = 0.0f;
        float k1 = 0.0f, k2 = 0.0f, p1 = 0.0f, p2 = 0.0f, k3 = 0.0f;
        bool distorted = false;
    };

    void configure(const Intrinsics& c) noexcept {
        width_ = c.width;
        height_ = c.height;
        k_ = {static_cast<float>(c.fx),           static_cast<float>(c.fy),           static_cast<float>(c.cx),
              static_cast<float>(c.cy),           static_cast<float>(c.distortion[0]), static_cast<float>(c.distortion[1]),
              static_cast<float>(c.distortion[2]), static_cast<float>(c.distortion[3]), static_cast<float>(c.distortion[4]),
              c.hasDistortion()};
    }

    // The nearest pixel (pixel centres at integer coordinates) of colour-frame point (x, y, z);
    // false when the point is behind the camera or falls outside the image.
    bool nearestPixel(float x, float y, float z, float& u, float& v) const noexcept {
        if (!(z > 0.0f)) return false;
        float nx = x / z;
        float ny = y / z;
        if (k_.distorted) {
            const float r2 = nx * nx + ny * ny;
            const float radial = 1.0f + r2 * (k_.k1 + r2 * (k_.k2 + r2 * k_.k3));
            const float xd = nx * radial + 2.0f * k_.p1 * nx * ny + k_.p2 * (r2 + 2.0f * nx * nx);
            const float yd = ny * radial + k_.p1 * (r2 + 2.0f * ny * ny) + 2.0f * k_.p2 * nx * ny;
            nx = xd;
            ny = yd;
        }
        u = std::floor(k_.fx * nx + k_.cx + 0.5f);
        v = std::floor(k_.fy * ny + k_.cy + 0.5f);
        return u >= 0.0f && v >= 0.0f && u < static_cast<float>(width_) && v < static_cast<float>(height_);
    }

    float fx() const noexcept { return k_.fx; }
    const Coefficients& coefficients() const noexcept { return k_; }

private:
    int width_ = 0;
    int height_ = 0;
    Coefficients k_{};
};

}  // namespace pickline::registration
