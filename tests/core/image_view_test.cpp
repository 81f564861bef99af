#include "algorithms/core/image_view.hpp"

#include <array>
#include <cstdint>
#include <string>

#include <gtest/gtest.h>

namespace pickline {
namespace {

TEST(ImageView, WrapsStridedMemory) {
    std::array<std::uint16_t, 4 * 3> buf{};
    auto v = DepthView::wrap(buf.data(), 3, 3, 4 * sizeof(std::uint16_t), sizeof buf, "depth");
    ASSERT_TRUE(v) << v.error().message();
    v->at(2, 1) = 700;
    EXPECT_EQ(buf[1 * 4 + 2], 700);
    EXPECT_FALSE(v->isPacked());
    ConstDepthView c = *v;
    EXPECT_EQ(c.at(2, 1), 700);
    EXPECT_TRUE(v->contains(2, 2));
    EXPECT_FALSE(v->contains(3, 0));
    EXPECT_FALSE(v->contains(-1, 0));
}

TEST(ImageView, RejectsShortStrideAndSmallBuffer) {
    std::array<std::uint8_t, 10> buf{};
    auto shortStride = LabelView::wrap(buf.data(), 5, 2, 4, sizeof buf, "labels");
    ASSERT_FALSE(shortStride);
    EXPECT_NE(std::string(shortStride.error().message()).find("labels"), std::string::npos);
    auto tooSmall = LabelView::wrap(buf.data(), 5, 3, 5, sizeof buf, "labels");
    ASSERT_FALSE(tooSmall);
    EXPECT_EQ(tooSmall.error().code(), ErrorCode::kCapacity);
    std::array<Rgb8, 4> rgb{};
    auto oddStride = ColourView::wrap(rgb.data(), 1, 2, 4, sizeof rgb, "colour");
    EXPECT_FALSE(oddStride);
    EXPECT_FALSE(LabelView::wrap(nullptr, 2, 2, 2, 4, "labels"));
    EXPECT_FALSE(LabelView::wrap(buf.data(), 0, 2, 2, 4, "labels"));
}

TEST(ImageView, CheckSizeSaysWhatWasExpected) {
    std::array<std::uint16_t, 640 * 2> buf{};
    auto v = ConstDepthView::packed(buf.data(), 640, 2);
    auto s = checkSize(v, 512, 424, "depth frame");
    ASSERT_FALSE(s);
    EXPECT_STREQ(s.error().message(), "depth frame 512x424 expected, got 640x2");
    EXPECT_TRUE(checkSize(v, 640, 2, "depth frame"));
}

}  // namespace
}  // namespace pickline
