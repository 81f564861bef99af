// Per-pixel 3D coordinates at depth-camera resolution: three float planes (mm, depth camera
// frame). The memory belongs to whoever made the views (normally DepthRegistration's arena spans).
#pragma once

#include "algorithms/core/image_view.hpp"

namespace pickline::registration {

// A pixel without a usable depth (none, or outside the working range) has z_mm == kNoDepth_mm
// and x_mm == y_mm == 0. Valid pixels always have z_mm > 0, so `z_mm > 0` is the test.
inline constexpr float kNoDepth_mm = 0.0f;

inline bool hasDepth(float z_mm) noexcept { return z_mm > kNoDepth_mm; }

struct XyzPlanes {
    ImageView<const float> x_mm;
    ImageView<const float> y_mm;
    ImageView<const float> z_mm;

    int width() const noexcept { return z_mm.width(); }
    int height() const noexcept { return z_mm.height(); }
};

}  // namespace pickline::registration
