#include "algorithms/skeleton/branch_pruning.hpp"

#include <gtest/gtest.h>

#include "algorithms/skeleton/burr_removal.hpp"
#include "algorithms/skeleton/zhang_suen.hpp"
#include "tests/algorithms/skeleton/stage_fixture.hpp"
#include "tests/algorithms/skeleton/synthetic_twigs.hpp"
#include "tests/algorithms/skeleton/test_image.hpp"
#include "tests/support/alloc_guard.hpp"

namespace pickline::skeleton {
namespace {

using test::TestImage;

TestImage prune(const TestImage& in, const BranchPruningParams& params = {}) {
    auto stage = test::configureStage<BranchPruning>(params, in.width, in.height);
    TestImage out(in.width, in.height);
    auto status = stage.stage.process(in.view(), out.view());
    EXPECT_TRUE(status.has_value()) << (status ? "" : status.error().message());
    return out;
}

bool isSimplePaths(const TestImage& image) {
    for (int y = 0; y < image.height; ++y) {
        for (int x = 0; x < image.width; ++x) {
            if (image.at(x, y) != 0 && test::foregroundNeighbours(image, x, y) > 2) return false;
        }
    }
    return true;
}

// Fig. 6-e rebuilt: C1 at (5,5) with neighbours at FLAG 3 (NE), 6 (E), 7 (SW), 9 (SE); three pixels
// hang beyond NE, one beyond SW, two beyond SE; 11 pixels in all.
TestImage figure6e() {
    return test::imageFromText({
        "..........",
        "......#...",
        "......#...",
        "......#...",
        "......#...",
        ".....##...",
        "....#.#...",
        "...#...#..",
        "........#.",
        "..........",
    });
}

TEST(BranchPruning, ReproducesTheWorkedExampleOfFigure6e) {
    const TestImage image = figure6e();
    ASSERT_EQ(test::foregroundCount(image), 11);
    auto stage = test::configureStage<BranchPruning>(BranchPruningParams{}, image.width, image.height);
    TestImage out(image.width, image.height);
    ASSERT_TRUE(stage.stage.process(image.view(), out.view()).has_value());

    // C1 is the first branch point in the paper's order: SUM = 4, FLAG = {3, 6, 7, 9}.
    const auto first = stage.stage.firstBranchPoint();
    ASSERT_EQ(first.size(), 4u);
    EXPECT_EQ(first[0].flag, 3);
    EXPECT_EQ(first[1].flag, 6);
    EXPECT_EQ(first[2].flag, 7);
    EXPECT_EQ(first[3].flag, 9);
    // RTO{3} = 3/7, RTO{6} = 0, RTO{7} = 1/9, RTO{9} = 2/8.
    EXPECT_EQ(first[0].ownPart, 7u);
    EXPECT_EQ(first[0].otherPart, 3u);
    EXPECT_EQ(first[1].otherPart, 0u);
    EXPECT_EQ(first[2].ownPart, 9u);
    EXPECT_EQ(first[2].otherPart, 1u);
    EXPECT_EQ(first[3].ownPart, 8u);
    EXPECT_EQ(first[3].otherPart, 2u);

    // Steps 1 and 2: the point at FLAG 6 is deleted, and at FLAG 7 the small region with it.
    TestImage expected = image;
    expected.at(6, 5) = 0;  // FLAG 6
    expected.at(4, 6) = 0;  // FLAG 7
    expected.at(3, 7) = 0;  // the region beyond it
    EXPECT_EQ(out, expected) << test::imageToText(out);
    EXPECT_TRUE(isSimplePaths(out));
    EXPECT_EQ(stage.stage.stats().pixelsRemoved, 3u);
}

TEST(BranchPruning, RowMajorOrderStartsElsewhere) {
    // In raster order the pixel at FLAG 3 of C1 (SUM 3 with C1 and FLAG 6) comes first.
    BranchPruningParams params;
    params.scanOrder = PruningScanOrder::kRowMajor;
    auto stage = test::configureStage<BranchPruning>(params, 10, 10);
    const TestImage image = figure6e();
    TestImage out(10, 10);
    ASSERT_TRUE(stage.stage.process(image.view(), out.view()).has_value());
    ASSERT_EQ(stage.stage.firstBranchPoint().size(), 3u);
    EXPECT_TRUE(isSimplePaths(out));
}

TEST(BranchPruning, YShapeKeepsTrunkAndLongerArm) {
    TestImage image(40, 45);
    const int jx = 20, jy = 20;
    image.at(jx, jy) = 1;
    for (int i = 1; i <= 20; ++i) image.at(jx, jy + i) = 1;      // trunk down, 20 px
    for (int i = 1; i <= 8; ++i) image.at(jx - i, jy - i) = 1;   // arm up-left, 8 px
    for (int i = 1; i <= 12; ++i) image.at(jx + i, jy - i) = 1;  // arm up-right, 12 px
    TestImage expected = image;
    for (int i = 1; i <= 8; ++i) expected.at(jx - i, jy - i) = 0;
    EXPECT_EQ(prune(image), expected) << test::imageToText(prune(image));
}

TEST(BranchPruning, XShapeKeepsTheTwoLongestArms) {
    TestImage image(50, 50);
    const int jx = 25, jy = 25;
    image.at(jx, jy) = 1;
    for (int i = 1; i <= 10; ++i) image.at(jx, jy - i) = 1;  // N 10
    for (int i = 1; i <= 15; ++i) image.at(jx, jy + i) = 1;  // S 15
    for (int i = 1; i <= 5; ++i) image.at(jx + i, jy) = 1;   // E 5
    for (int i = 1; i <= 12; ++i) image.at(jx - i, jy) = 1;  // W 12
    // The arms touch diagonally next to the junction; the corner pixels count as branch points
    // too, so only the outcome is fixed: a simple path along W and S.
    const TestImage out = prune(image);
    EXPECT_TRUE(isSimplePaths(out));
    EXPECT_TRUE(test::isSubset(out, image));
    EXPECT_EQ(test::componentCount8(out), 1);
    EXPECT_EQ(out.at(jx - 12, jy), 1);
    EXPECT_EQ(out.at(jx, jy + 15), 1);
    EXPECT_EQ(out.at(jx, jy - 10), 0);
    EXPECT_EQ(out.at(jx + 5, jy), 0);
    EXPECT_EQ(test::foregroundCount(out), 12 + 15 + 1 - 1) << test::imageToText(out);
}

TEST(BranchPruning, LongTrunkLosesItsSideBranches) {
    TestImage image(70, 30);
    for (int x = 2; x <= 65; ++x) image.at(x, 15) = 1;
    for (int i = 1; i <= 4; ++i) image.at(10 + i, 15 - i) = 1;  // diagonal up
    for (int i = 1; i <= 6; ++i) image.at(25 - i, 15 + i) = 1;  // diagonal down
    for (int i = 1; i <= 3; ++i) image.at(40, 15 - i) = 1;      // square-on up
    for (int i = 1; i <= 7; ++i) image.at(52, 15 + i) = 1;      // square-on down
    const TestImage out = prune(image);
    EXPECT_TRUE(isSimplePaths(out)) << test::imageToText(out);
    EXPECT_EQ(test::componentCount8(out), 1);
    // Both trunk ends survive; nothing further than one pixel from the trunk row does.
    EXPECT_EQ(out.at(2, 15), 1);
    EXPECT_EQ(out.at(65, 15), 1);
    for (int y = 0; y < out.height; ++y) {
        for (int x = 0; x < out.width; ++x) {
            if (y < 14 || y > 16) {
                EXPECT_EQ(out.at(x, y), 0) << x << "," << y;
            }
        }
    }
    // A square-on branch point keeps the line one pixel off the row: still 64 pixels long.
    EXPECT_EQ(test::foregroundCount(out), 64);
}

TEST(BranchPruning, RandomSkeletonsBecomeSimplePathsInsideTheInput) {
    constexpr int kW = 90, kH = 70;
    auto thin = test::configureStage<ZhangSuenThinning>(ZhangSuenParams{}, kW, kH);
    auto burr = test::configureStage<BurrRemoval>(BurrRemovalParams{}, kW, kH);
    auto pruning = test::configureStage<BranchPruning>(BranchPruningParams{}, kW, kH);
    int pruned = 0;
    for (std::uint64_t seed = 1; seed <= 120; ++seed) {
        const TestImage mask = test::makeRandomMask(kW, kH, 0.03 + 0.01 * static_cast<double>(seed % 5),
                                                    1 + static_cast<int>(seed % 3), seed);
        TestImage skeleton(kW, kH), deburred(kW, kH), out(kW, kH);
        ASSERT_TRUE(thin.stage.process(mask.view(), skeleton.view()).has_value());
        const TestImage& input = (seed % 2 == 0) ? skeleton : deburred;
        ASSERT_TRUE(burr.stage.process(skeleton.view(), deburred.view()).has_value());
        ASSERT_TRUE(pruning.stage.process(input.view(), out.view()).has_value());
        ASSERT_TRUE(isSimplePaths(out)) << "seed " << seed << test::imageToText(out);
        ASSERT_TRUE(test::isSubset(out, input)) << "seed " << seed;
        EXPECT_EQ(test::componentCount8(out), test::componentCount8(input)) << "seed " << seed;
        pruned += pruning.stage.stats().branchPoints > 0 ? 1 : 0;
    }
    EXPECT_GT(pruned, 100);
}

TEST(BranchPruning, BoundedSearchEqualsWholeRegionSearch) {
    constexpr int kW = 120, kH = 90;
    auto thin = test::configureStage<ZhangSuenThinning>(ZhangSuenParams{}, kW, kH);
    BranchPruningParams whole;
    whole.boundedSearch = false;
    auto bounded = test::configureStage<BranchPruning>(BranchPruningParams{}, kW, kH);
    auto plain = test::configureStage<BranchPruning>(whole, kW, kH);
    for (std::uint64_t seed = 1; seed <= 150; ++seed) {
        // Denser masks thin to skeletons with loops, where the two searches meet.
        const TestImage mask = test::makeRandomMask(kW, kH, 0.02 + 0.03 * static_cast<double>(seed % 6),
                                                    1 + static_cast<int>(seed % 3), seed);
        TestImage skeleton(kW, kH), a(kW, kH), b(kW, kH);
        ASSERT_TRUE(thin.stage.process(mask.view(), skeleton.view()).has_value());
        ASSERT_TRUE(bounded.stage.process(skeleton.view(), a.view()).has_value());
        ASSERT_TRUE(plain.stage.process(skeleton.view(), b.view()).has_value());
        ASSERT_EQ(a, b) << "seed " << seed;
        const auto fa = bounded.stage.firstBranchPoint();
        const auto fb = plain.stage.firstBranchPoint();
        ASSERT_EQ(fa.size(), fb.size());
        for (std::size_t i = 0; i < fa.size(); ++i) {
            EXPECT_EQ(fa[i].flag, fb[i].flag);
            if (fb[i].otherPart != 0) {
                EXPECT_EQ(fa[i].ownPart, fb[i].ownPart) << "seed " << seed;
                EXPECT_EQ(fa[i].otherPart, fb[i].otherPart) << "seed " << seed;
            }
        }
        EXPECT_EQ(bounded.stage.stats().pixelsRemoved, plain.stage.stats().pixelsRemoved);
    }
    // A ring with a tail: the searches around a ring pixel meet and the whole search decides.
    TestImage ring(20, 20);
    for (int i = 3; i <= 12; ++i) ring.at(i, 3) = ring.at(i, 12) = ring.at(3, i) = ring.at(12, i) = 1;
    for (int x = 13; x <= 18; ++x) ring.at(x, 8) = 1;
    TestImage a(20, 20), b(20, 20);
    auto boundedRing = test::configureStage<BranchPruning>(BranchPruningParams{}, 20, 20);
    auto plainRing = test::configureStage<BranchPruning>(whole, 20, 20);
    ASSERT_TRUE(boundedRing.stage.process(ring.view(), a.view()).has_value());
    ASSERT_TRUE(plainRing.stage.process(ring.view(), b.view()).has_value());
    EXPECT_EQ(a, b);
    EXPECT_TRUE(isSimplePaths(a));
}

TEST(BranchPruning, ProcessesInPlace) {
    TestImage image = figure6e();
    const TestImage expected = prune(image);
    auto stage = test::configureStage<BranchPruning>(BranchPruningParams{}, 10, 10);
    ASSERT_TRUE(stage.stage.process(image.view(), image.view()).has_value());
    EXPECT_EQ(image, expected);
}

TEST(BranchPruning, ProcessAllocatesNothingAfterWarmUp) {
    TestImage mask = test::makeTwigScene(test::TwigSceneParams{});
    for (auto& v : mask.pixels) v = v == 2 ? 1 : 0;
    TestImage skeleton(mask.width, mask.height), out(mask.width, mask.height);
    auto thin = test::configureStage<ZhangSuenThinning>(ZhangSuenParams{}, 512, 424);
    ASSERT_TRUE(thin.stage.process(mask.view(), skeleton.view()).has_value());
    auto pruning = test::configureStage<BranchPruning>(BranchPruningParams{}, 512, 424);
    ASSERT_TRUE(pruning.stage.process(skeleton.view(), out.view()).has_value());
    EXPECT_GT(pruning.stage.stats().branchPoints, 0u);
    EXPECT_TRUE(isSimplePaths(out));
    test::AllocationGuard guard;
    for (int i = 0; i < 50; ++i) (void)pruning.stage.process(skeleton.view(), out.view());
    EXPECT_EQ(guard.total(), 0u);
}

TEST(BranchPruning, RejectsMismatchedSizes) {
    auto stage = test::configureStage<BranchPruning>(BranchPruningParams{}, 10, 10);
    TestImage in(10, 10), out(9, 10), big(11, 10);
    EXPECT_FALSE(stage.stage.process(in.view(), out.view()).has_value());
    TestImage bigOut(11, 10);
    auto tooBig = stage.stage.process(big.view(), bigOut.view());
    ASSERT_FALSE(tooBig.has_value());
    EXPECT_EQ(tooBig.error().code(), ErrorCode::kCapacity);
}

}  // namespace
}  // namespace pickline::skeleton
