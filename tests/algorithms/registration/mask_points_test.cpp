#include "algorithms/registration/mask_points.hpp"

#include <vector>

#include <gtest/gtest.h>

#include "tests/support/alloc_guard.hpp"

namespace pickline::registration {
namespace {

struct Planes {
    std::vector<float> x, y, z;
    XyzPlanes view(int w, int h) const {
        return {ImageView<const float>::packed(x.data(), w, h), ImageView<const float>::packed(y.data(), w, h),
                ImageView<const float>::packed(z.data(), w, h)};
    }
};

TEST(MaskPoints, KeepsMaskedPixelsWithDepthAndTheirPixelIndex) {
    const int w = 4, h = 3;
    Planes p{std::vector<float>(12), std::vector<float>(12), std::vector<float>(12)};
    for (int i = 0; i < 12; ++i) {
        p.x[static_cast<std::size_t>(i)] = static_cast<float>(i);
        p.y[static_cast<std::size_t>(i)] = static_cast<float>(-i);
        p.z[static_cast<std::size_t>(i)] = i == 5 ? kNoDepth_mm : 600.0f + static_cast<float>(i);
    }
    std::vector<std::uint8_t> mask = {0, 1, 0, 0,  0, 1, 1, 0,  0, 0, 0, 255};
    auto arena = Arena::create(4096);
    ASSERT_TRUE(arena);
    auto cloud = PointCloud::create(*arena, 8, "cloud");
    ASSERT_TRUE(cloud);
    auto s = maskToPoints(ConstLabelView::packed(mask.data(), w, h), p.view(w, h), *cloud);
    ASSERT_TRUE(s);
    EXPECT_EQ(s->maskPixels, 4u);
    EXPECT_EQ(s->noDepth, 1u);  // pixel 5
    EXPECT_EQ(s->added, 3u);
    ASSERT_EQ(cloud->size(), 3u);
    const std::uint32_t expected[] = {1, 6, 11};
    for (std::size_t i = 0; i < 3; ++i) {
        EXPECT_EQ(cloud->pixel()[i], expected[i]);
        EXPECT_EQ(cloud->x()[i], static_cast<float>(expected[i]));
        EXPECT_EQ(cloud->z()[i], 600.0f + static_cast<float>(expected[i]));
    }
}

TEST(MaskPoints, OverflowIsCountedAndSizesChecked) {
    const int w = 8, h = 8;
    Planes p{std::vector<float>(64, 1.0f), std::vector<float>(64, 2.0f), std::vector<float>(64, 700.0f)};
    std::vector<std::uint8_t> mask(64, 1);
    auto arena = Arena::create(4096);
    auto cloud = PointCloud::create(*arena, 10, "cloud");
    ASSERT_TRUE(cloud);
    auto s = maskToPoints(ConstLabelView::packed(mask.data(), w, h), p.view(w, h), *cloud);
    ASSERT_TRUE(s);
    EXPECT_EQ(s->added, 10u);
    EXPECT_EQ(s->overflow, 54u);
    EXPECT_EQ(cloud->overflowCount(), 54u);
    auto bad = maskToPoints(ConstLabelView::packed(mask.data(), 4, 16), p.view(w, h), *cloud);
    ASSERT_FALSE(bad);
    EXPECT_EQ(bad.error().code(), ErrorCode::kFormat);
    test::AllocationGuard guard;
    for (int i = 0; i < 100; ++i) ASSERT_TRUE(maskToPoints(ConstLabelView::packed(mask.data(), w, h), p.view(w, h), *cloud));
    EXPECT_EQ(guard.total(), 0u);
}

}  // namespace
}  // namespace pickline::registration
