// Our Zhang-Suen against OpenCV contrib's cv::ximgproc::thinning(THINNING_ZHANGSUEN), host only.
//
// The two run the same conditions (B in 2..6, A = 1, the two product rules per sub-iteration) and
// the same parallel sub-iterations until nothing changes. One difference: OpenCV never examines
// the outermost rows and columns of the image (its loops run from 1 to size - 2), so pixels there
// are never deleted yet still count as neighbours; we treat everything outside the image as
// background and examine every pixel. So the results are equal when nothing touches the image
// border, and in general ours equals OpenCV's on the mask framed by one background pixel.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/ximgproc.hpp>

#include "algorithms/skeleton/zhang_suen.hpp"
#include "tests/algorithms/skeleton/stage_fixture.hpp"
#include "tests/algorithms/skeleton/synthetic_twigs.hpp"
#include "tests/algorithms/skeleton/test_image.hpp"

namespace pickline::skeleton {
namespace {

using test::TestImage;

// OpenCV's thinning of `mask` inside a frame of `frame` background pixels, cropped back.
TestImage opencvThinning(const TestImage& mask, int frame) {
    cv::Mat src(mask.height + 2 * frame, mask.width + 2 * frame, CV_8UC1, cv::Scalar(0));
    for (int y = 0; y < mask.height; ++y) {
        for (int x = 0; x < mask.width; ++x) src.at<std::uint8_t>(y + frame, x + frame) = mask.at(x, y) != 0 ? 255 : 0;
    }
    cv::Mat dst;
    cv::ximgproc::thinning(src, dst, cv::ximgproc::THINNING_ZHANGSUEN);
    TestImage out(mask.width, mask.height);
    for (int y = 0; y < mask.height; ++y) {
        for (int x = 0; x < mask.width; ++x) out.at(x, y) = dst.at<std::uint8_t>(y + frame, x + frame) != 0 ? 1 : 0;
    }
    return out;
}

TestImage ours(ZhangSuenThinning& stage, const TestImage& mask) {
    TestImage out(mask.width, mask.height);
    EXPECT_TRUE(stage.process(mask.view(), out.view()).has_value());
    return out;
}

TEST(ZhangSuenOpenCv, IdenticalWhenNothingTouchesTheBorder) {
    auto stage = test::configureStage<ZhangSuenThinning>(ZhangSuenParams{}, 70, 50);
    for (std::uint64_t seed = 1; seed <= 200; ++seed) {
        TestImage mask = test::makeRandomMask(70, 50, 0.02 + 0.05 * static_cast<double>(seed % 8),
                                              static_cast<int>(seed % 4), seed);
        for (int x = 0; x < mask.width; ++x) mask.at(x, 0) = mask.at(x, mask.height - 1) = 0;
        for (int y = 0; y < mask.height; ++y) mask.at(0, y) = mask.at(mask.width - 1, y) = 0;
        ASSERT_EQ(ours(stage.stage, mask), opencvThinning(mask, 0)) << "seed " << seed;
    }
}

TEST(ZhangSuenOpenCv, IdenticalToOpenCvOnTheFramedMask) {
    auto stage = test::configureStage<ZhangSuenThinning>(ZhangSuenParams{}, 512, 424);
    for (std::uint64_t seed = 1; seed <= 60; ++seed) {
        const TestImage mask = test::makeRandomMask(40, 30, 0.1 + 0.1 * static_cast<double>(seed % 6),
                                                    static_cast<int>(seed % 3), seed);
        ASSERT_EQ(ours(stage.stage, mask), opencvThinning(mask, 1)) << "seed " << seed;
    }
    TestImage scene = test::makeTwigScene(test::TwigSceneParams{});
    for (auto& v : scene.pixels) v = v != 0 ? 1 : 0;
    EXPECT_EQ(ours(stage.stage, scene), opencvThinning(scene, 1));
}

TEST(ZhangSuenOpenCv, DiffersOnlyAtTheBorderWhenTheMaskTouchesIt) {
    // A full image is the clearest case: OpenCV keeps the whole outer ring.
    TestImage full(20, 12, 1);
    auto stage = test::configureStage<ZhangSuenThinning>(ZhangSuenParams{}, 20, 12);
    const TestImage a = ours(stage.stage, full);
    const TestImage b = opencvThinning(full, 0);
    EXPECT_NE(a, b);
    EXPECT_EQ(b.at(0, 0), 1);
    EXPECT_EQ(b.at(19, 11), 1);
    EXPECT_EQ(a, opencvThinning(full, 1));
}

}  // namespace
}  // namespace pickline::skeleton
