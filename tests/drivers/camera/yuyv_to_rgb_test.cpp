// YUYV 4:2:2 to RGB8, BT.601 limited range: reference colours and the row kernel against the
// per-pixel formula.
#include "drivers/camera/yuyv_to_rgb.hpp"

#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

namespace pickline {
namespace {

TEST(YuyvToRgb, ReferenceColours) {
    EXPECT_EQ(yuvToRgb8(16, 128, 128), (Rgb8{0, 0, 0}));        // black
    EXPECT_EQ(yuvToRgb8(235, 128, 128), (Rgb8{255, 255, 255}));  // white
    EXPECT_EQ(yuvToRgb8(81, 90, 240), (Rgb8{255, 0, 0}));        // BT.601 red
    EXPECT_EQ(yuvToRgb8(0, 0, 0).g, 135);                        // out-of-range input clamps, no wrap
    EXPECT_EQ(yuvToRgb8(255, 255, 255).r, 255);
}

TEST(YuyvToRgb, RowKernelMatchesThePixelFormulaAndSharesChroma) {
    constexpr int kWidth = 6;
    constexpr int kHeight = 3;
    constexpr std::size_t kStride = kWidth * 2 + 8;  // padded rows
    std::vector<std::uint8_t> yuyv(kStride * kHeight, 0xEE);
    for (int y = 0; y < kHeight; ++y) {
        for (int i = 0; i < kWidth * 2; ++i) {
            yuyv[static_cast<std::size_t>(y) * kStride + static_cast<std::size_t>(i)] =
                static_cast<std::uint8_t>(37 * y + 23 * i + 11);
        }
    }
    std::vector<Rgb8> rgb(kWidth * kHeight);
    yuyvToRgb8(yuyv.data(), kStride, ColourView::packed(rgb.data(), kWidth, kHeight));
    for (int y = 0; y < kHeight; ++y) {
        const std::uint8_t* in = yuyv.data() + static_cast<std::size_t>(y) * kStride;
        for (int x = 0; x < kWidth; ++x) {
            const std::uint8_t* pair = in + (x / 2) * 4;
            const Rgb8 want = yuvToRgb8(pair[(x % 2) * 2], pair[1], pair[3]);
            EXPECT_EQ(rgb[static_cast<std::size_t>(y * kWidth + x)], want) << x << "," << y;
        }
    }
}

}  // namespace
}  // namespace pickline
