#include "algorithms/segmentation/dnn/colour_resampler.hpp"

#include <cstdlib>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "tests/support/alloc_guard.hpp"

namespace pickline::segmentation {
namespace {

std::vector<Rgb8> noiseImage(int w, int h, unsigned seed) {
    std::vector<Rgb8> img(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
    unsigned s = seed;
    for (Rgb8& p : img) {
        s = s * 1664525u + 1013904223u;
        p = Rgb8{static_cast<std::uint8_t>(s >> 24), static_cast<std::uint8_t>(s >> 16), static_cast<std::uint8_t>(s >> 8)};
    }
    return img;
}

struct Resized {
    std::vector<Rgb8> pixels;
    bool ok = false;
};

Resized resample(ResizeKind kind, const std::vector<Rgb8>& src, int w, int h, int tw, int th) {
    auto arena = Arena::create(1 << 20);
    EXPECT_TRUE(arena.has_value());
    ColourResampler r;
    Resized out;
    out.pixels.resize(static_cast<std::size_t>(tw) * static_cast<std::size_t>(th));
    if (!r.configure(kind, w, h, tw, th, *arena)) return out;
    out.ok = r.run(ConstColourView::packed(src.data(), w, h), out.pixels).has_value();
    return out;
}

// Largest difference of any channel from cv::resize with `interpolation`.
int maxDifferenceFromOpenCv(ResizeKind kind, int interpolation, int w, int h, int tw, int th) {
    const std::vector<Rgb8> src = noiseImage(w, h, static_cast<unsigned>(w * 31 + tw));
    const Resized ours = resample(kind, src, w, h, tw, th);
    EXPECT_TRUE(ours.ok);
    const cv::Mat in(h, w, CV_8UC3, const_cast<Rgb8*>(src.data()));
    cv::Mat theirs;
    cv::resize(in, theirs, cv::Size(tw, th), 0, 0, interpolation);
    int worst = 0;
    for (int y = 0; y < th; ++y) {
        for (int x = 0; x < tw; ++x) {
            const cv::Vec3b c = theirs.at<cv::Vec3b>(y, x);
            const Rgb8 o = ours.pixels[static_cast<std::size_t>(y * tw + x)];
            worst = std::max({worst, std::abs(c[0] - o.r), std::abs(c[1] - o.g), std::abs(c[2] - o.b)});
        }
    }
    return worst;
}

TEST(ColourResampler, AreaAndLinearAreWithinOneLevelOfOpenCv) {
    // Whole and fractional shrink factors, as from camera sizes to network inputs.
    EXPECT_LE(maxDifferenceFromOpenCv(ResizeKind::kArea, cv::INTER_AREA, 640, 480, 64, 48), 1);
    EXPECT_LE(maxDifferenceFromOpenCv(ResizeKind::kArea, cv::INTER_AREA, 640, 480, 320, 192), 1);
    EXPECT_LE(maxDifferenceFromOpenCv(ResizeKind::kArea, cv::INTER_AREA, 100, 70, 33, 29), 1);
    EXPECT_LE(maxDifferenceFromOpenCv(ResizeKind::kLinear, cv::INTER_LINEAR, 640, 480, 320, 192), 1);
    EXPECT_LE(maxDifferenceFromOpenCv(ResizeKind::kLinear, cv::INTER_LINEAR, 32, 24, 64, 48), 1);
    EXPECT_LE(maxDifferenceFromOpenCv(ResizeKind::kLinear, cv::INTER_LINEAR, 100, 70, 33, 29), 1);
}

TEST(ColourResampler, NearestPicksFloorOfScaledIndexAndSameSizeCopies) {
    const std::vector<Rgb8> src = noiseImage(10, 4, 7);
    const Resized r = resample(ResizeKind::kNearest, src, 10, 4, 4, 2);
    ASSERT_TRUE(r.ok);
    const int sx[4] = {0, 2, 5, 7};  // floor(x * 10 / 4)
    const int sy[2] = {0, 2};
    for (int y = 0; y < 2; ++y) {
        for (int x = 0; x < 4; ++x) {
            EXPECT_EQ(r.pixels[static_cast<std::size_t>(y * 4 + x)], src[static_cast<std::size_t>(sy[y] * 10 + sx[x])]);
        }
    }
    for (ResizeKind kind : {ResizeKind::kNearest, ResizeKind::kLinear, ResizeKind::kArea}) {
        const Resized same = resample(kind, src, 10, 4, 10, 4);
        ASSERT_TRUE(same.ok);
        EXPECT_EQ(same.pixels, src) << static_cast<int>(kind);
    }
}

TEST(ColourResampler, RefusesAnotherFrameSizeAndAllocatesNothing) {
    auto arena = Arena::create(1 << 20);
    ASSERT_TRUE(arena.has_value());
    ColourResampler r;
    ASSERT_TRUE(r.configure(ResizeKind::kArea, 64, 48, 20, 15, *arena).has_value());
    std::vector<Rgb8> src = noiseImage(64, 48, 3);
    std::vector<Rgb8> out(20 * 15);
    const auto wrong = r.run(ConstColourView::packed(src.data(), 48, 64), out);
    ASSERT_FALSE(wrong.has_value());
    EXPECT_STREQ(wrong.error().message(), "dnn: colour frame 48x64, configured for 64x48");
    test::AllocationGuard guard;
    for (int i = 0; i < 50; ++i) ASSERT_TRUE(r.run(ConstColourView::packed(src.data(), 64, 48), out).has_value());
    EXPECT_EQ(guard.total(), 0u);
}

}  // namespace
}  // namespace pickline::segmentation
