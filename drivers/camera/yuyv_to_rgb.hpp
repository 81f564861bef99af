// YUYV 4:2:2 (V4L2_PIX_FMT_YUYV: Y0 U Y1 V per pixel pair) to RGB8, ITU-R BT.601 limited range,
// the encoding UVC colour cameras (RealSense D4xx RGB node included) send. Integer arithmetic
// with 8 fractional bits, so x86 and aarch64 give the same bytes:
//   c = Y - 16, d = U - 128, e = V - 128
//   R = clamp((298 c + 409 e + 128) >> 8)
//   G = clamp((298 c - 100 d - 208 e + 128) >> 8)
//   B = clamp((298 c + 516 d + 128) >> 8)
// (1.164, 1.596, 0.391, 0.813, 2.018 scaled by 256: within one level of the real-valued matrix.)
#pragma once

#include <cstddef>
#include <cstdint>

#include "algorithms/core/image_view.hpp"

namespace pickline {

// One pixel: the scalar reference the row kernel must match exactly.
Rgb8 yuvToRgb8(std::uint8_t y, std::uint8_t u, std::uint8_t v) noexcept;

// Converts `height` rows of YUYV at `yuyv` (rows `strideBytes` apart, each at least 2 * width
// bytes) into `out` (width x height). `out.width()` must be even (YUYV carries pixel pairs).
void yuyvToRgb8(const std::uint8_t* yuyv, std::size_t strideBytes, const ColourView& out) noexcept;

}  // namespace pickline
