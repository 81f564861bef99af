#include "drivers/camera/yuyv_to_rgb.hpp"

namespace pickline {

namespace {

inline std::uint8_t clampByte(int value) noexcept {
    return static_cast<std::uint8_t>(value < 0 ? 0 : (value > 255 ? 255 : value));
}

}  // namespace

Rgb8 yuvToRgb8(std::uint8_t y, std::uint8_t u, std::uint8_t v) noexcept {
    const int c = 298 * (static_cast<int>(y) - 16) + 128;
    const int d = static_cast<int>(u) - 128;
    const int e = static_cast<int>(v) - 128;
    // Arithmetic right shift of a negative int is defined (C++20) and floors, as the formula means.
    return Rgb8{clampByte((c + 409 * e) >> 8), clampByte((c - 100 * d - 208 * e) >> 8),
                clampByte((c + 516 * d) >> 8)};
}

void yuyvToRgb8(const std::uint8_t* yuyv, std::size_t strideBytes, const ColourView& out) noexcept {
    const int pairs = out.width() / 2;
    for (int row = 0; row < out.height(); ++row) {
        const std::uint8_t* in = yuyv + static_cast<std::size_t>(row) * strideBytes;
        Rgb8* px = out.row(row);
        // The chroma terms are shared by the two pixels of a pair: computed once.
        for (int i = 0; i < pairs; ++i, in += 4, px += 2) {
            const int d = static_cast<int>(in[1]) - 128;
            const int e = static_cast<int>(in[3]) - 128;
            const int rTerm = 409 * e;
            const int gTerm = -100 * d - 208 * e;
            const int bTerm = 516 * d;
            const int c0 = 298 * (static_cast<int>(in[0]) - 16) + 128;
            const int c1 = 298 * (static_cast<int>(in[2]) - 16) + 128;
            px[0] = Rgb8{clampByte((c0 + rTerm) >> 8), clampByte((c0 + gTerm) >> 8),
                         clampByte((c0 + bTerm) >> 8)};
            px[1] = Rgb8{clampByte((c1 + rTerm) >> 8), clampByte((c1 + gTerm) >> 8),
                         clampByte((c1 + bTerm) >> 8)};
        }
    }
}

}  // namespace pickline
