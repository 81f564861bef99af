// One object a detector found in the colour image: an axis-aligned box in colour-image pixels,
// edge coordinates (the image spans [0, width] x [0, height]; pixel (u, v) covers [u, u + 1) x
// [v, v + 1), so the pixel-centre coordinate of x is x - 0.5), its score and class.
#pragma once

#include <cstdint>

namespace pickline::detection {

struct Detection {
    float x0_px = 0.0f;  // left, top, right, bottom edges, x0 <= x1, y0 <= y1
    float y0_px = 0.0f;
    float x1_px = 0.0f;
    float y1_px = 0.0f;
    float score = 0.0f;          // objectness x class score, in [0, 1] for a sigmoid head
    std::int32_t classId = 0;    // column of the class among the model card's classes

    float centreX_px() const noexcept { return 0.5f * (x0_px + x1_px); }
    float centreY_px() const noexcept { return 0.5f * (y0_px + y1_px); }
    float width_px() const noexcept { return x1_px - x0_px; }
    float height_px() const noexcept { return y1_px - y0_px; }
};

}  // namespace pickline::detection
