#include "algorithms/morphology/thick_branch_removal.hpp"

#include <algorithm>
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include "algorithms/core/labels.hpp"
#include "algorithms/core/random.hpp"
#include "tests/support/alloc_guard.hpp"

namespace pickline::morphology {
namespace {

constexpr int kW = 200;
constexpr int kH = 120;
constexpr float kFocal = 530.0f;  // a 1920x1080 Kinect V2 colour image reduced by 2

struct Map {
    std::vector<std::uint8_t> px = std::vector<std::uint8_t>(kW * kH, kLabelBackground);
    void fill(int x0, int y0, int x1, int y1, std::uint8_t label) {
        for (int y = y0; y <= y1; ++y)
            for (int x = x0; x <= x1; ++x) px[static_cast<std::size_t>(y * kW + x)] = label;
    }
    std::uint8_t at(int x, int y) const { return px[static_cast<std::size_t>(y * kW + x)]; }
    ConstLabelView view() const { return ConstLabelView::packed(px.data(), kW, kH); }
};

float constantDepth(const void* context, int, int) { return *static_cast<const float*>(context); }

struct Fixture {
    Arena arena = std::move(*Arena::create(4u << 20));
    ThickBranchRemoval stage;
    Status configure(ThickBranchParams p = {}) { return stage.configure(p, kFocal, kW, kH, arena); }
};

// A 12-cell-wide main branch (at 1000 mm: 22.6 mm) with a 2-cell twig (3.8 mm) growing up from it.
Map branchWithTwig() {
    Map m;
    m.fill(10, 60, 189, 71, kLabelTwig);
    m.fill(100, 10, 101, 59, kLabelTwig);
    m.fill(95, 2, 106, 9, kLabelFruit);
    return m;
}

TEST(ThickBranchRemoval, RemovesTheWholeMainBranchAndKeepsTheTwig) {
    Fixture f;
    ASSERT_TRUE(f.configure());
    const Map in = branchWithTwig();
    Map out;
    float z = 1000.0f;
    ASSERT_TRUE(f.stage.process(in.view(), LabelView::packed(out.px.data(), kW, kH), {&z, constantDepth}));
    for (int y = 60; y <= 71; ++y)
        for (int x = 10; x <= 189; ++x) ASSERT_EQ(out.at(x, y), kLabelBackground) << x << "," << y;
    // The twig survives except within the margin of the branch's edge.
    for (int y = 10; y <= 57; ++y) {
        EXPECT_EQ(out.at(100, y), kLabelTwig) << y;
        EXPECT_EQ(out.at(101, y), kLabelTwig) << y;
    }
    EXPECT_EQ(out.at(100, 5), kLabelFruit);
    EXPECT_EQ(f.stage.stats().removedPixels, 180u * 12u + 2u * (59u - 57u));
    EXPECT_GT(f.stage.stats().corePixels, 0u);
}

TEST(ThickBranchRemoval, WidthIsJudgedInMillimetres) {
    // The same 12-cell branch at 400 mm is 9 mm wide: half-width 4.5 mm < 5 mm, so it stays.
    Fixture f;
    ASSERT_TRUE(f.configure());
    const Map in = branchWithTwig();
    Map out;
    float z = 400.0f;
    ASSERT_TRUE(f.stage.process(in.view(), LabelView::packed(out.px.data(), kW, kH), {&z, constantDepth}));
    EXPECT_EQ(f.stage.stats().removedPixels, 0u);
    EXPECT_EQ(out.px, in.px);
}

TEST(ThickBranchRemoval, UnknownDepthUsesTheNearFallback) {
    // No depth: 550 mm, where 12 cells are 12.5 mm (half 6.2 mm): still a main branch.
    Fixture f;
    ASSERT_TRUE(f.configure());
    const Map in = branchWithTwig();
    Map out;
    ASSERT_TRUE(f.stage.process(in.view(), LabelView::packed(out.px.data(), kW, kH), {}));
    EXPECT_EQ(out.at(50, 65), kLabelBackground);
    EXPECT_EQ(out.at(100, 30), kLabelTwig);
    // A 6-cell branch (6.2 mm at 550 mm) is a twig by the same rule.
    Map thin;
    thin.fill(10, 60, 189, 65, kLabelTwig);
    ASSERT_TRUE(f.stage.process(thin.view(), LabelView::packed(out.px.data(), kW, kH), {}));
    EXPECT_EQ(f.stage.stats().removedPixels, 0u);
}

TEST(ThickBranchRemoval, InPlaceEqualsSeparateOutputAndAllocatesNothing) {
    Fixture f;
    ASSERT_TRUE(f.configure());
    const Map in = branchWithTwig();
    Map out;
    float z = 900.0f;
    ASSERT_TRUE(f.stage.process(in.view(), LabelView::packed(out.px.data(), kW, kH), {&z, constantDepth}));
    Map inPlace = in;
    test::AllocationGuard guard;
    for (int i = 0; i < 5; ++i) {
        inPlace = in;
        ASSERT_TRUE(f.stage.process(inPlace.view(), LabelView::packed(inPlace.px.data(), kW, kH),
                                    {&z, constantDepth}));
    }
    EXPECT_EQ(guard.total(), 0u);
    EXPECT_EQ(inPlace.px, out.px);
}

// Random bars and blobs of twig (discs of radius 1-20 cells) and fruit, at random depths: the split
// passes (fused sweeps, row ranges, the reconstruction's passes in the other order) give the plain
// passes' output pixel for pixel.
TEST(ThickBranchRemoval, SplitPassesEqualThePlainPasses) {
    Random random(77);
    for (int trial = 0; trial < 60; ++trial) {
        Map in;
        // Thick bars across the map (main branches running off its edges), then the blobs.
        const int bars = static_cast<int>(random.below(4));
        for (int b = 0; b < bars; ++b) {
            const int y0 = static_cast<int>(random.below(kH)), y1 = static_cast<int>(random.below(kH));
            const int half = 1 + static_cast<int>(random.below(10));
            for (int x = 0; x < kW; ++x) {
                const int yc = y0 + (y1 - y0) * x / kW;
                for (int y = std::max(0, yc - half); y <= std::min(kH - 1, yc + half); ++y) {
                    in.px[static_cast<std::size_t>(y * kW + x)] = kLabelTwig;
                }
            }
        }
        const int blobs = 5 + static_cast<int>(random.below(40));
        for (int b = 0; b < blobs; ++b) {
            const int cx = static_cast<int>(random.below(kW)), cy = static_cast<int>(random.below(kH));
            const int r = 1 + static_cast<int>(random.below(20));
            const std::uint8_t label = random.below(4) == 0 ? kLabelFruit : kLabelTwig;
            for (int y = std::max(0, cy - r); y <= std::min(kH - 1, cy + r); ++y) {
                for (int x = std::max(0, cx - r); x <= std::min(kW - 1, cx + r); ++x) {
                    if ((x - cx) * (x - cx) + (y - cy) * (y - cy) <= r * r) in.px[static_cast<std::size_t>(y * kW + x)] = label;
                }
            }
        }
        float z = 550.0f + static_cast<float>(random.below(650));
        Map plain, split;
        ThickBranchParams p;
        p.coreHalfWidth_mm = 2.0f + static_cast<float>(random.below(6));
        p.marginPx = static_cast<int>(random.below(3));
        Fixture a, b;
        p.splitPasses = false;
        ASSERT_TRUE(a.configure(p));
        p.splitPasses = true;
        ASSERT_TRUE(b.configure(p));
        ASSERT_TRUE(a.stage.process(in.view(), LabelView::packed(plain.px.data(), kW, kH), {&z, constantDepth}));
        ASSERT_TRUE(b.stage.process(in.view(), LabelView::packed(split.px.data(), kW, kH), {&z, constantDepth}));
        EXPECT_EQ(plain.px, split.px) << "trial " << trial;
        EXPECT_EQ(a.stage.stats().removedPixels, b.stage.stats().removedPixels);
        EXPECT_EQ(a.stage.stats().corePixels, b.stage.stats().corePixels);
    }
}

TEST(ThickBranchRemoval, RejectsBadParametersAndOversizedMaps) {
    Fixture f;
    ThickBranchParams bad;
    bad.coreHalfWidth_mm = 0.0f;
    EXPECT_FALSE(f.configure(bad));
    ASSERT_TRUE(f.configure());
    std::vector<std::uint8_t> big(static_cast<std::size_t>((kW + 1) * kH));
    EXPECT_FALSE(f.stage.process(ConstLabelView::packed(big.data(), kW + 1, kH),
                                 LabelView::packed(big.data(), kW + 1, kH), {}));
}

}  // namespace
}  // namespace pickline::morphology
