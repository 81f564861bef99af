#include "algorithms/morphology/hole_fill.hpp"

#include <gtest/gtest.h>

#include <deque>
#include <vector>

#include "algorithms/core/random.hpp"
#include "tests/algorithms/skeleton/stage_fixture.hpp"
#include "tests/algorithms/skeleton/synthetic_twigs.hpp"
#include "tests/algorithms/skeleton/test_image.hpp"
#include "tests/support/alloc_guard.hpp"

namespace pickline::morphology {
namespace {

using test::TestImage;

TestImage fill(const TestImage& in, const HoleFillParams& params = {}) {
    auto stage = test::configureStage<HoleFill>(params, in.width, in.height);
    TestImage out(in.width, in.height);
    auto status = stage.stage.process(in.view(), out.view());
    EXPECT_TRUE(status.has_value()) << (status ? "" : status.error().message());
    return out;
}

// The definition, level by level: filled(p) >= t exactly when p cannot reach the border through
// pixels of level < t. One breadth-first search per level.
TestImage referenceFill(const TestImage& in, const HoleFillParams& params) {
    std::vector<int> levelOf(256, 0);
    for (int i = 0; i < params.levelCount; ++i) levelOf[params.levelOrder[static_cast<std::size_t>(i)]] = i;
    const int w = in.width, h = in.height;
    std::vector<int> level(static_cast<std::size_t>(w * h), 0);
    for (int t = 1; t < params.levelCount; ++t) {
        std::vector<char> reached(static_cast<std::size_t>(w * h), 0);
        std::deque<int> queue;
        auto low = [&](int x, int y) { return levelOf[in.at(x, y)] < t; };
        for (int y = 0; y < h; ++y) {
            for (int x = 0; x < w; ++x) {
                if ((x == 0 || y == 0 || x == w - 1 || y == h - 1) && low(x, y)) {
                    reached[static_cast<std::size_t>(y * w + x)] = 1;
                    queue.push_back(y * w + x);
                }
            }
        }
        while (!queue.empty()) {
            const int p = queue.front();
            queue.pop_front();
            for (int dy = -1; dy <= 1; ++dy) {
                for (int dx = -1; dx <= 1; ++dx) {
                    if (dx == 0 && dy == 0) continue;
                    if (params.connectivity == 4 && dx != 0 && dy != 0) continue;
                    const int x = p % w + dx, y = p / w + dy;
                    if (x < 0 || y < 0 || x >= w || y >= h || !low(x, y)) continue;
                    if (reached[static_cast<std::size_t>(y * w + x)] != 0) continue;
                    reached[static_cast<std::size_t>(y * w + x)] = 1;
                    queue.push_back(y * w + x);
                }
            }
        }
        for (int i = 0; i < w * h; ++i) {
            if (reached[static_cast<std::size_t>(i)] == 0) level[static_cast<std::size_t>(i)] = t;
        }
    }
    TestImage out = in;
    for (int i = 0; i < w * h; ++i) {
        const auto u = static_cast<std::size_t>(i);
        if (level[u] > levelOf[in.pixels[u]]) out.pixels[u] = params.levelOrder[static_cast<std::size_t>(level[u])];
    }
    return out;
}

TEST(HoleFill, FillsHolesByTheirLowestWall) {
    // 2 twig ring with a background hole; 1 fruit ring with one; a ring of both; a gap to the
    // border that is no hole; fruit closed in by twig.
    const TestImage in = test::imageFromText({
        "......................",
        ".222...111...2221.....",
        ".202...101...2001.....",
        ".222...111...2111.....",
        "......................",
        ".222...22222..........",
        ".2.....21112..........",
        ".222...22222..........",
        "......................",
    });
    const TestImage expected = test::imageFromText({
        "......................",
        ".222...111...2221.....",
        ".222...111...2111.....",
        ".222...111...2111.....",
        "......................",
        ".222...22222..........",
        ".2.....22222..........",
        ".222...22222..........",
        "......................",
    });
    EXPECT_EQ(fill(in), expected) << test::imageToText(fill(in));
}

TEST(HoleFill, ConnectivityDecidesWhetherADiagonalWallCloses) {
    const TestImage in = test::imageFromText({
        ".......",
        "...2...",
        "..202..",
        "...2...",
        ".......",
    });
    TestImage closed = in;
    closed.at(3, 2) = 2;
    EXPECT_EQ(fill(in), closed);  // 4-connected paths cannot slip between diagonal twig pixels
    HoleFillParams eight;
    eight.connectivity = 8;
    EXPECT_EQ(fill(in, eight), in);
}

TEST(HoleFill, LabelsOutsideTheOrderRankAsBackground) {
    const TestImage in = test::imageFromText({
        ".....",
        ".222.",
        ".232.",
        ".222.",
        ".....",
    });
    TestImage expected = in;
    expected.at(2, 2) = 2;  // a leaf pixel inside twig is a hole of the grey image too
    EXPECT_EQ(fill(in), expected);
}

TEST(HoleFill, EqualsTheLevelByLevelDefinitionOnRandomMaps) {
    for (std::uint64_t seed = 1; seed <= 80; ++seed) {
        Random random(seed);
        const int w = 3 + static_cast<int>(random.below(40));
        const int h = 3 + static_cast<int>(random.below(30));
        TestImage in(w, h);
        const double pTwig = random.uniform(0.1, 0.6), pFruit = random.uniform(0.0, 0.4);
        for (auto& v : in.pixels) {
            const double u = random.uniform();
            v = u < pTwig ? 2 : u < pTwig + pFruit ? 1 : (random.below(20) == 0 ? 3 : 0);
        }
        for (const int connectivity : {4, 8}) {
            HoleFillParams params;
            params.connectivity = connectivity;
            ASSERT_EQ(fill(in, params), referenceFill(in, params)) << "seed " << seed << test::imageToText(in);
        }
        HoleFillParams reordered;
        reordered.levelOrder = {kLabelBackground, kLabelTwig, kLabelFruit};
        ASSERT_EQ(fill(in, reordered), referenceFill(in, reordered)) << "seed " << seed;
    }
}

TEST(HoleFill, FillsTheDepthHolesOfATwigScene) {
    const TestImage in = test::makeTwigScene(test::TwigSceneParams{});
    auto stage = test::configureStage<HoleFill>(HoleFillParams{}, 512, 424);
    TestImage out(512, 424);
    ASSERT_TRUE(stage.stage.process(in.view(), out.view()).has_value());
    EXPECT_GT(stage.stage.stats().pixelsFilled, 10u);  // holes inside the 3-px twigs
    EXPECT_EQ(out, referenceFill(in, HoleFillParams{}));
    // In place gives the same.
    TestImage same = in;
    ASSERT_TRUE(stage.stage.process(same.view(), same.view()).has_value());
    EXPECT_EQ(same, out);
}

TEST(HoleFill, ProcessAllocatesNothingAfterWarmUp) {
    const TestImage in = test::makeTwigScene(test::TwigSceneParams{});
    TestImage out(512, 424);
    auto stage = test::configureStage<HoleFill>(HoleFillParams{}, 512, 424);
    ASSERT_TRUE(stage.stage.process(in.view(), out.view()).has_value());
    test::AllocationGuard guard;
    for (int i = 0; i < 50; ++i) (void)stage.stage.process(in.view(), out.view());
    EXPECT_EQ(guard.total(), 0u);
}

TEST(HoleFill, RejectsBadInputAndParameters) {
    auto stage = test::configureStage<HoleFill>(HoleFillParams{}, 16, 16);
    TestImage big(17, 16), out(17, 16), in(16, 16), wrong(16, 15);
    auto tooBig = stage.stage.process(big.view(), out.view());
    ASSERT_FALSE(tooBig.has_value());
    EXPECT_EQ(tooBig.error().code(), ErrorCode::kCapacity);
    EXPECT_FALSE(stage.stage.process(in.view(), wrong.view()).has_value());
    Arena sizing = Arena::sizing();
    HoleFill bad;
    HoleFillParams params;
    params.connectivity = 6;
    EXPECT_FALSE(bad.configure(params, 16, 16, sizing).has_value());
    params = {};
    params.levelOrder = {0, 1, 1};
    EXPECT_FALSE(bad.configure(params, 16, 16, sizing).has_value());
    params = {};
    params.levelCount = 0;
    EXPECT_FALSE(bad.configure(params, 16, 16, sizing).has_value());
}

}  // namespace
}  // namespace pickline::morphology
