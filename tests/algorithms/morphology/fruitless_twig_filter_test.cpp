#include <algorithm>
#include "algorithms/morphology/fruitless_twig_filter.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "algorithms/core/random.hpp"
#include "tests/algorithms/skeleton/stage_fixture.hpp"
#include "tests/algorithms/skeleton/synthetic_twigs.hpp"
#include "tests/algorithms/skeleton/test_image.hpp"
#include "tests/support/alloc_guard.hpp"

namespace pickline::morphology {
namespace {

using test::TestImage;

TestImage filter(const TestImage& in, const FruitlessTwigParams& params = {}) {
    auto stage = test::configureStage<FruitlessTwigFilter>(params, in.width, in.height);
    TestImage out(in.width, in.height);
    auto status = stage.stage.process(in.view(), out.view());
    EXPECT_TRUE(status.has_value()) << (status ? "" : status.error().message());
    return out;
}

// The paper's steps literally: every twig pixel looks at its whole window; regions by flood fill.
TestImage referenceFilter(const TestImage& in, const FruitlessTwigParams& params) {
    const int r = params.windowSize / 2;
    const int w = in.width, h = in.height;
    std::vector<int> region(static_cast<std::size_t>(w * h), -1);
    std::vector<char> fruitful;
    std::vector<int> stack;
    for (int start = 0; start < w * h; ++start) {
        if (in.pixels[static_cast<std::size_t>(start)] != params.twigLabel || region[static_cast<std::size_t>(start)] >= 0) continue;
        const int id = static_cast<int>(fruitful.size());
        fruitful.push_back(0);
        region[static_cast<std::size_t>(start)] = id;
        stack.push_back(start);
        while (!stack.empty()) {
            const int p = stack.back();
            stack.pop_back();
            const int px = p % w, py = p / w;
            for (int dy = -r; dy <= r; ++dy) {
                for (int dx = -r; dx <= r; ++dx) {
                    const int x = px + dx, y = py + dy;
                    if (x >= 0 && y >= 0 && x < w && y < h && in.at(x, y) == params.fruitLabel) fruitful.back() = 1;
                }
            }
            for (int dy = -1; dy <= 1; ++dy) {
                for (int dx = -1; dx <= 1; ++dx) {
                    const int x = px + dx, y = py + dy;
                    if (x < 0 || y < 0 || x >= w || y >= h || in.at(x, y) != params.twigLabel) continue;
                    if (region[static_cast<std::size_t>(y * w + x)] >= 0) continue;
                    region[static_cast<std::size_t>(y * w + x)] = id;
                    stack.push_back(y * w + x);
                }
            }
        }
    }
    TestImage out(w, h);
    for (int i = 0; i < w * h; ++i) {
        const int id = region[static_cast<std::size_t>(i)];
        out.pixels[static_cast<std::size_t>(i)] = (id >= 0 && fruitful[static_cast<std::size_t>(id)] != 0) ? 1 : 0;
    }
    return out;
}

TEST(FruitlessTwigFilter, KeepsARegionWithFruitInsideTheWindowOnly) {
    // Twig A (row 1) ends 3 columns from fruit: inside 7x7. Twig B (row 6) ends 4 away: outside.
    const TestImage in = test::imageFromText({
        "..............",
        ".22222..1.....",
        "..............",
        "..............",
        "..............",
        "..............",
        ".22222...1....",
        "..............",
    });
    const TestImage expected = test::imageFromText({
        "..............",
        ".#####........",
        "..............",
        "..............",
        "..............",
        "..............",
        "..............",
        "..............",
    });
    auto stage = test::configureStage<FruitlessTwigFilter>(FruitlessTwigParams{}, 14, 8);
    TestImage out(14, 8);
    ASSERT_TRUE(stage.stage.process(in.view(), out.view()).has_value());
    EXPECT_EQ(out, expected) << test::imageToText(out);
    EXPECT_EQ(stage.stage.stats().regions, 2u);
    EXPECT_EQ(stage.stage.stats().regionsKept, 1u);
    FruitlessTwigParams wide;
    wide.windowSize = 9;
    TestImage both = expected;
    for (int x = 1; x <= 5; ++x) both.at(x, 6) = 1;
    EXPECT_EQ(filter(in, wide), both);
}

TEST(FruitlessTwigFilter, RegionsAreEightConnected) {
    // A diagonal staircase is one region: fruit near one end keeps all of it.
    const TestImage in = test::imageFromText({
        "1.........",
        ".2........",
        "..2.......",
        "...2......",
        "....2.....",
        ".....2....",
        "......2...",
        ".......2..",
        "..........",
    });
    const TestImage out = filter(in);
    for (int i = 1; i <= 7; ++i) EXPECT_EQ(out.at(i, i), 1) << i;
}

TEST(FruitlessTwigFilter, MergesRegionsThatMeetLateInTheScan) {
    // A "U" whose arms get different provisional labels and meet in the last row; fruit touches
    // only the right arm's top.
    const TestImage in = test::imageFromText({
        ".2.....21",
        ".2.....2.",
        ".2.....2.",
        ".2222222.",
    });
    const TestImage out = filter(in);
    for (std::size_t i = 0; i < in.pixels.size(); ++i) {
        EXPECT_EQ(out.pixels[i], in.pixels[i] == 2 ? 1 : 0) << i;
    }
}

TEST(FruitlessTwigFilter, EqualsTheLiteralStepsOnRandomMaps) {
    for (std::uint64_t seed = 1; seed <= 120; ++seed) {
        Random random(seed);
        const int w = 1 + static_cast<int>(random.below(50));
        const int h = 1 + static_cast<int>(random.below(40));
        TestImage in(w, h);
        const double pTwig = random.uniform(0.05, 0.5), pFruit = random.uniform(0.0, 0.02);
        for (auto& v : in.pixels) {
            const double u = random.uniform();
            v = u < pTwig ? 2 : u < pTwig + pFruit ? 1 : 0;
        }
        FruitlessTwigParams params;
        params.windowSize = 1 + 2 * static_cast<int>(seed % 5);
        ASSERT_EQ(filter(in, params), referenceFilter(in, params)) << "seed " << seed << test::imageToText(in);
    }
}

// The reported box is the bounding box of the output's twig pixels, empty when there is none.
TEST(FruitlessTwigFilter, ReportsTheBoundingBoxOfTheKeptTwigs) {
    int empty = 0;
    for (std::uint64_t seed = 1; seed <= 120; ++seed) {
        Random random(seed);
        const int w = 1 + static_cast<int>(random.below(70));
        const int h = 1 + static_cast<int>(random.below(40));
        TestImage in(w, h);
        const double pTwig = random.uniform(0.0, 0.3), pFruit = random.uniform(0.0, 0.01);
        for (auto& v : in.pixels) {
            const double u = random.uniform();
            v = u < pTwig ? 2 : u < pTwig + pFruit ? 1 : 0;
        }
        auto stage = test::configureStage<FruitlessTwigFilter>(FruitlessTwigParams{}, w, h);
        TestImage out(w, h);
        ASSERT_TRUE(stage.stage.process(in.view(), out.view()));
        int x0 = w, y0 = h, x1 = -1, y1 = -1;
        for (int y = 0; y < h; ++y) {
            for (int x = 0; x < w; ++x) {
                if (out.pixels[static_cast<std::size_t>(y * w + x)] == 0) continue;
                x0 = std::min(x0, x);
                x1 = std::max(x1, x);
                y0 = std::min(y0, y);
                y1 = std::max(y1, y);
            }
        }
        const FruitlessTwigStats& s = stage.stage.stats();
        if (x1 < 0) {
            ++empty;
            EXPECT_LT(s.keptX1, s.keptX0) << "seed " << seed;
            continue;
        }
        EXPECT_EQ(s.keptX0, x0) << "seed " << seed;
        EXPECT_EQ(s.keptX1, x1) << "seed " << seed;
        EXPECT_EQ(s.keptY0, y0) << "seed " << seed;
        EXPECT_EQ(s.keptY1, y1) << "seed " << seed;
    }
    EXPECT_GT(empty, 0);   // both cases occur
    EXPECT_LT(empty, 120);
}

TEST(FruitlessTwigFilter, DropsTheFruitlessTwigsOfAScene) {
    test::TwigSceneParams scene;
    const TestImage in = test::makeTwigScene(scene);
    auto stage = test::configureStage<FruitlessTwigFilter>(FruitlessTwigParams{}, 512, 424);
    TestImage out(512, 424);
    ASSERT_TRUE(stage.stage.process(in.view(), out.view()).has_value());
    EXPECT_EQ(out, referenceFilter(in, FruitlessTwigParams{}));
    EXPECT_LT(stage.stage.stats().regionsKept, stage.stage.stats().regions);
    EXPECT_GT(stage.stage.stats().regionsKept, 0u);
}

TEST(FruitlessTwigFilter, ProcessAllocatesNothingAfterWarmUp) {
    const TestImage in = test::makeTwigScene(test::TwigSceneParams{});
    TestImage out(512, 424);
    auto stage = test::configureStage<FruitlessTwigFilter>(FruitlessTwigParams{}, 512, 424);
    ASSERT_TRUE(stage.stage.process(in.view(), out.view()).has_value());
    test::AllocationGuard guard;
    for (int i = 0; i < 50; ++i) (void)stage.stage.process(in.view(), out.view());
    EXPECT_EQ(guard.total(), 0u);
}

TEST(FruitlessTwigFilter, RejectsBadInputAndParameters) {
    auto stage = test::configureStage<FruitlessTwigFilter>(FruitlessTwigParams{}, 8, 8);
    TestImage big(9, 8), out(9, 8), in(8, 8), wrong(8, 7);
    EXPECT_EQ(stage.stage.process(big.view(), out.view()).error().code(), ErrorCode::kCapacity);
    EXPECT_FALSE(stage.stage.process(in.view(), wrong.view()).has_value());
    Arena sizing = Arena::sizing();
    FruitlessTwigFilter bad;
    FruitlessTwigParams params;
    params.windowSize = 6;
    EXPECT_FALSE(bad.configure(params, 8, 8, sizing).has_value());
    params = {};
    params.fruitLabel = params.twigLabel;
    EXPECT_FALSE(bad.configure(params, 8, 8, sizing).has_value());
}

}  // namespace
}  // namespace pickline::morphology
