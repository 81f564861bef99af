#include "algorithms/skeleton/burr_removal.hpp"

#include <gtest/gtest.h>

#include "algorithms/skeleton/zhang_suen.hpp"
#include "tests/algorithms/skeleton/stage_fixture.hpp"
#include "tests/algorithms/skeleton/synthetic_twigs.hpp"
#include "tests/algorithms/skeleton/test_image.hpp"
#include "tests/support/alloc_guard.hpp"

namespace pickline::skeleton {
namespace {

using test::TestImage;

TestImage deburr(const TestImage& in, const BurrRemovalParams& params = {}) {
    auto stage = test::configureStage<BurrRemoval>(params, in.width, in.height);
    TestImage out(in.width, in.height);
    auto status = stage.stage.process(in.view(), out.view());
    EXPECT_TRUE(status.has_value()) << (status ? "" : status.error().message());
    return out;
}

// A horizontal line y = 2 from x = 1 to 30 with a vertical spur of `spur` pixels below x = 15.
TestImage lineWithSpur(int spur) {
    TestImage image(32, 16);
    for (int x = 1; x <= 30; ++x) image.at(x, 2) = 1;
    for (int i = 1; i <= spur; ++i) image.at(15, 2 + i) = 1;
    return image;
}

TEST(BurrRemoval, RemovesAShortSpurAndKeepsTheLine) {
    const TestImage out = deburr(lineWithSpur(3));
    EXPECT_EQ(out, lineWithSpur(0)) << test::imageToText(out);
}

TEST(BurrRemoval, KeepsASpurAsLongAsTheThreshold) {
    BurrRemovalParams params;
    params.maxSpurLength = 5;
    EXPECT_EQ(deburr(lineWithSpur(5), params), lineWithSpur(5));
    EXPECT_EQ(deburr(lineWithSpur(4), params), lineWithSpur(0));
}

TEST(BurrRemoval, AtAForkOfTwoShortArmsRemovesOnlyTheShorter) {
    // Trunk y = 10, x = 1..25; at its end (25, 10) two arms: 3 pixels up-right, 5 down-right.
    TestImage image(40, 20);
    for (int x = 1; x <= 25; ++x) image.at(x, 10) = 1;
    for (int i = 1; i <= 3; ++i) image.at(25 + i, 10 - i) = 1;
    for (int i = 1; i <= 5; ++i) image.at(25 + i, 10 + i) = 1;
    TestImage expected = image;
    for (int i = 1; i <= 3; ++i) expected.at(25 + i, 10 - i) = 0;
    EXPECT_EQ(deburr(image), expected) << test::imageToText(deburr(image));
}

TEST(BurrRemoval, KeepsTheLineEndAtAnLCornerTriangle) {
    // The corner (1,2)-(2,2) leaves pixels with three neighbours that are no fork.
    const TestImage image = test::imageFromText({
        ".#....",
        ".#....",
        ".##...",
        "..#...",
        "..#...",
        "..#...",
        "..#...",
        "..#...",
        "..#...",
        "..#...",
        "..#...",
        "..#...",
        "..#...",
        "..#...",
    });
    EXPECT_EQ(deburr(image), image);
}

TEST(BurrRemoval, IsolatedSegmentsStayUnlessShorterThanTheMinimum) {
    TestImage image(30, 10);
    for (int x = 2; x <= 6; ++x) image.at(x, 2) = 1;    // 5 pixels
    for (int x = 2; x <= 25; ++x) image.at(x, 6) = 1;   // 24 pixels
    image.at(28, 8) = 1;                                // a lone pixel
    EXPECT_EQ(deburr(image), image);
    BurrRemovalParams params;
    params.minComponentLength = 6;
    TestImage expected = image;
    for (int x = 2; x <= 6; ++x) expected.at(x, 2) = 0;
    expected.at(28, 8) = 0;
    EXPECT_EQ(deburr(image, params), expected);
}

TEST(BurrRemoval, RemovesNestedSpursAndCountsThem) {
    // A side branch (x = 20, y = 3..8) off a long trunk carries its own 2-pixel spur.
    TestImage image(50, 12);
    for (int x = 1; x <= 45; ++x) image.at(x, 2) = 1;
    for (int y = 3; y <= 8; ++y) image.at(20, y) = 1;
    image.at(21, 6) = 1;
    image.at(22, 6) = 1;
    auto stage = test::configureStage<BurrRemoval>(BurrRemovalParams{}, 50, 12);
    TestImage out(50, 12);
    ASSERT_TRUE(stage.stage.process(image.view(), out.view()).has_value());
    TestImage trunk(50, 12);
    for (int x = 1; x <= 45; ++x) trunk.at(x, 2) = 1;
    EXPECT_EQ(out, trunk) << test::imageToText(out);
    EXPECT_EQ(stage.stage.stats().pixelsRemoved, 8u);
    EXPECT_TRUE(stage.stage.stats().stable);
    BurrRemovalParams none;
    none.maxRounds = 0;
    EXPECT_EQ(deburr(image, none), image);
}

TEST(BurrRemoval, NeverDisconnectsOrAddsOnThinnedRandomMasks) {
    auto thin = test::configureStage<ZhangSuenThinning>(ZhangSuenParams{}, 80, 60);
    auto burr = test::configureStage<BurrRemoval>(BurrRemovalParams{}, 80, 60);
    for (std::uint64_t seed = 1; seed <= 60; ++seed) {
        const TestImage mask = test::makeRandomMask(80, 60, 0.05, 2 + static_cast<int>(seed % 3), seed);
        TestImage skeleton(80, 60), out(80, 60);
        ASSERT_TRUE(thin.stage.process(mask.view(), skeleton.view()).has_value());
        ASSERT_TRUE(burr.stage.process(skeleton.view(), out.view()).has_value());
        EXPECT_TRUE(test::isSubset(out, skeleton)) << seed;
        EXPECT_EQ(test::componentCount8(out), test::componentCount8(skeleton)) << seed;
    }
}

TEST(BurrRemoval, ProcessAllocatesNothingAfterWarmUp) {
    TestImage mask = test::makeTwigScene(test::TwigSceneParams{});
    for (auto& v : mask.pixels) v = v == 2 ? 1 : 0;
    TestImage skeleton(mask.width, mask.height), out(mask.width, mask.height);
    auto thin = test::configureStage<ZhangSuenThinning>(ZhangSuenParams{}, 512, 424);
    ASSERT_TRUE(thin.stage.process(mask.view(), skeleton.view()).has_value());
    auto burr = test::configureStage<BurrRemoval>(BurrRemovalParams{}, 512, 424);
    ASSERT_TRUE(burr.stage.process(skeleton.view(), out.view()).has_value());
    EXPECT_GT(burr.stage.stats().spursRemoved, 0u);
    test::AllocationGuard guard;
    for (int i = 0; i < 50; ++i) (void)burr.stage.process(skeleton.view(), out.view());
    EXPECT_EQ(guard.total(), 0u);
}

TEST(BurrRemoval, RejectsBadParameters) {
    Arena sizing = Arena::sizing();
    BurrRemoval stage;
    BurrRemovalParams bad;
    bad.maxSpurLength = -1;
    EXPECT_FALSE(stage.configure(bad, 10, 10, sizing).has_value());
    bad = {};
    bad.maxRounds = -2;
    EXPECT_FALSE(stage.configure(bad, 10, 10, sizing).has_value());
}

}  // namespace
}  // namespace pickline::skeleton
