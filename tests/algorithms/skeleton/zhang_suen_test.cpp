#include "algorithms/skeleton/zhang_suen.hpp"

#include <gtest/gtest.h>

#include "algorithms/skeleton/neighbourhood.hpp"
#include "tests/algorithms/skeleton/stage_fixture.hpp"
#include "tests/algorithms/skeleton/synthetic_twigs.hpp"
#include "tests/algorithms/skeleton/test_image.hpp"
#include "tests/support/alloc_guard.hpp"

namespace pickline::skeleton {
namespace {

using test::TestImage;

TestImage thinFast(ZhangSuenThinning& stage, const TestImage& in) {
    TestImage out(in.width, in.height);
    auto status = stage.process(in.view(), out.view());
    EXPECT_TRUE(status.has_value()) << (status ? "" : status.error().message());
    return out;
}

TestImage thinReference(ZhangSuenReference& stage, const TestImage& in) {
    TestImage out(in.width, in.height);
    auto status = stage.process(in.view(), out.view());
    EXPECT_TRUE(status.has_value()) << (status ? "" : status.error().message());
    return out;
}

TEST(ZhangSuenTable, MatchesTheConditionsOnHandPickedNeighbourhoods) {
    // Bits: N NE E SE S SW W NW.
    EXPECT_EQ(kZhangSuenTable[0x00], 0);     // isolated pixel: B = 0
    EXPECT_EQ(kZhangSuenTable[0x01], 0);     // end point: B = 1
    EXPECT_EQ(kZhangSuenTable[0xFF], 0);     // interior: B = 8
    EXPECT_EQ(kZhangSuenTable[0x11], 0);     // N and S: A = 2, a line pixel
    // North edge of a thick horizontal bar: E, SE, S, SW, W set. Rule 1 fails on P4*P6*P8 = 1,
    // rule 2 passes (P2 = 0): the first sub-iteration peels south and east, the second north.
    EXPECT_EQ(kZhangSuenTable[0x7C], 2);
    // South edge: W, NW, N, NE, E set: P6 = 0 and P4*P8 set: rule 1 (P2*P4*P6 = 0, P4*P6*P8 = 0)
    // passes, rule 2 needs P2*P4*P8 = 0 and fails.
    EXPECT_EQ(kZhangSuenTable[0xC7], 1);
    EXPECT_EQ(kNeighbourCountTable[0xFF], 8);
    EXPECT_EQ(kRingGroupsTable[0x11], 2);  // N and S
    EXPECT_EQ(kRingGroupsTable[0x05], 1);  // N and E touch diagonally
    EXPECT_EQ(kRingGroupsTable[0x55], 1);  // N E S W form a ring
    EXPECT_EQ(kRingGroupsTable[0xAA], 4);  // the four diagonals are apart
    EXPECT_EQ(kRingGroupOf[0x11][0], 0x01);  // N alone, S apart
    EXPECT_EQ(kRingGroupOf[0x07][0], 0x07);  // N NE E
    EXPECT_EQ(kRingGroupOf[0x45][6], 0x45);  // W N E: W touches N, N touches E
}

TEST(ZhangSuen, ThinsABarToALineInsideIt) {
    TestImage bar(30, 11);
    for (int y = 3; y <= 7; ++y) {
        for (int x = 3; x <= 26; ++x) bar.at(x, y) = 1;
    }
    auto fast = test::configureStage<ZhangSuenThinning>(ZhangSuenParams{}, 30, 11);
    const TestImage out = thinFast(fast.stage, bar);
    EXPECT_TRUE(test::isSubset(out, bar));
    EXPECT_EQ(test::componentCount8(out), 1);
    // One pixel thick: no column holds two pixels away from the line's ends.
    for (int x = 6; x <= 23; ++x) {
        int n = 0;
        for (int y = 0; y < 11; ++y) n += out.at(x, y);
        EXPECT_EQ(n, 1) << "column " << x << test::imageToText(out);
    }
    EXPECT_TRUE(fast.stage.stats().converged);
}

TEST(ZhangSuen, KeepsLinesAndSinglePixels) {
    const TestImage line = test::imageFromText({
        "..........",
        ".#........",
        "..#####...",
        ".......#..",
        "........#.",
        "..........",
    });
    auto fast = test::configureStage<ZhangSuenThinning>(ZhangSuenParams{}, 10, 6);
    EXPECT_EQ(thinFast(fast.stage, line), line);
    TestImage dot(5, 5);
    dot.at(2, 2) = 1;
    auto small = test::configureStage<ZhangSuenThinning>(ZhangSuenParams{}, 5, 5);
    EXPECT_EQ(thinFast(small.stage, dot), dot);
}

TEST(ZhangSuen, FastEqualsReferenceOnRandomMasks) {
    constexpr int kW = 61, kH = 47;
    auto fast = test::configureStage<ZhangSuenThinning>(ZhangSuenParams{}, kW, kH);
    auto reference = test::configureStage<ZhangSuenReference>(ZhangSuenParams{}, kW, kH);
    int nonTrivial = 0;
    for (std::uint64_t seed = 1; seed <= 300; ++seed) {
        const double density = 0.02 + 0.6 * static_cast<double>(seed % 10) / 10.0;
        const int grow = static_cast<int>(seed % 4);
        const int w = 5 + static_cast<int>(seed * 7 % (kW - 5));
        const int h = 3 + static_cast<int>(seed * 13 % (kH - 3));
        const TestImage mask = test::makeRandomMask(w, h, density, grow, seed);
        const TestImage a = thinFast(fast.stage, mask);
        const TestImage b = thinReference(reference.stage, mask);
        ASSERT_EQ(a, b) << "seed " << seed << test::imageToText(mask) << test::imageToText(a)
                        << test::imageToText(b);
        nonTrivial += (a != mask) ? 1 : 0;
    }
    EXPECT_GT(nonTrivial, 200);  // most masks were actually thinned
}

TEST(ZhangSuen, FastEqualsReferenceOnTwigScenes) {
    for (const auto& [w, h] : {std::pair{512, 424}, std::pair{848, 480}}) {
        auto fast = test::configureStage<ZhangSuenThinning>(ZhangSuenParams{}, w, h);
        auto reference = test::configureStage<ZhangSuenReference>(ZhangSuenParams{}, w, h);
        for (std::uint64_t seed = 1; seed <= 4; ++seed) {
            test::TwigSceneParams params;
            params.width = w;
            params.height = h;
            params.seed = seed;
            TestImage mask = test::makeTwigScene(params);
            for (auto& v : mask.pixels) v = v != 0 ? 1 : 0;  // fruit blobs too: thick shapes
            const TestImage a = thinFast(fast.stage, mask);
            ASSERT_EQ(a, thinReference(reference.stage, mask)) << "scene " << w << "x" << h << " seed " << seed;
            EXPECT_LT(test::foregroundCount(a), test::foregroundCount(mask) / 2);
        }
    }
}

TEST(ZhangSuen, FastEqualsReferenceBeyondTheStampRange) {
    // A blob this thick needs more than the 127 sub-iterations the fast form's stamps cover
    // before they are cleared and reused.
    TestImage blob(300, 300);
    for (int y = 5; y < 295; ++y) {
        for (int x = 5; x < 295; ++x) blob.at(x, y) = ((x * 7 + y * 13) % 97 == 0) ? 0 : 1;
    }
    auto fast = test::configureStage<ZhangSuenThinning>(ZhangSuenParams{}, 300, 300);
    auto reference = test::configureStage<ZhangSuenReference>(ZhangSuenParams{}, 300, 300);
    const TestImage a = thinFast(fast.stage, blob);
    EXPECT_GT(fast.stage.stats().subIterations, 130);
    EXPECT_EQ(a, thinReference(reference.stage, blob));
}

TEST(ZhangSuen, IterationLimitStopsBothImplementationsAtTheSameState) {
    const TestImage mask = test::makeRandomMask(40, 30, 0.3, 3, 99);
    for (int limit = 1; limit <= 4; ++limit) {
        ZhangSuenParams params;
        params.maxIterations = limit;
        auto fast = test::configureStage<ZhangSuenThinning>(params, 40, 30);
        auto reference = test::configureStage<ZhangSuenReference>(params, 40, 30);
        EXPECT_EQ(thinFast(fast.stage, mask), thinReference(reference.stage, mask)) << limit;
    }
}

TEST(ZhangSuen, ProcessesInPlace) {
    TestImage mask = test::makeRandomMask(33, 21, 0.2, 2, 5);
    auto fast = test::configureStage<ZhangSuenThinning>(ZhangSuenParams{}, 33, 21);
    const TestImage expected = thinFast(fast.stage, mask);
    ASSERT_TRUE(fast.stage.process(mask.view(), mask.view()).has_value());
    EXPECT_EQ(mask, expected);
}

TEST(ZhangSuen, RejectsBadSizesAndParameters) {
    auto fast = test::configureStage<ZhangSuenThinning>(ZhangSuenParams{}, 20, 10);
    TestImage big(21, 10), out(21, 10), small(20, 10), wrong(19, 10);
    auto tooBig = fast.stage.process(big.view(), out.view());
    ASSERT_FALSE(tooBig.has_value());
    EXPECT_EQ(tooBig.error().code(), ErrorCode::kCapacity);
    auto mismatch = fast.stage.process(small.view(), wrong.view());
    ASSERT_FALSE(mismatch.has_value());
    EXPECT_EQ(mismatch.error().code(), ErrorCode::kFormat);
    Arena sizing = Arena::sizing();
    ZhangSuenThinning stage;
    ZhangSuenParams bad;
    bad.maxIterations = -1;
    EXPECT_FALSE(stage.configure(bad, 20, 10, sizing).has_value());
    EXPECT_FALSE(stage.configure(ZhangSuenParams{}, 0, 10, sizing).has_value());
}

TEST(ZhangSuen, ProcessAllocatesNothingAfterWarmUp) {
    test::TwigSceneParams params;
    TestImage mask = test::makeTwigScene(params);
    TestImage out(mask.width, mask.height);
    auto fast = test::configureStage<ZhangSuenThinning>(ZhangSuenParams{}, 512, 424);
    auto reference = test::configureStage<ZhangSuenReference>(ZhangSuenParams{}, 512, 424);
    ASSERT_TRUE(fast.stage.process(mask.view(), out.view()).has_value());
    ASSERT_TRUE(reference.stage.process(mask.view(), out.view()).has_value());
    test::AllocationGuard guard;
    for (int i = 0; i < 20; ++i) {
        (void)fast.stage.process(mask.view(), out.view());
        (void)reference.stage.process(mask.view(), out.view());
    }
    EXPECT_EQ(guard.total(), 0u);
}

}  // namespace
}  // namespace pickline::skeleton
