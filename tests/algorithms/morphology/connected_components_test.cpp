#include "algorithms/morphology/connected_components.hpp"

#include <cstdint>
#include <map>
#include <vector>

#include <gtest/gtest.h>

#include "algorithms/core/random.hpp"
#include "tests/support/alloc_guard.hpp"

namespace pickline::morphology {
namespace {

struct Labelled {
    Arena arena;
    ConnectedComponents cc;
};

std::unique_ptr<Labelled> labelledWith(const ComponentParams& params, int w, int h) {
    Arena sizing = Arena::sizing();
    ConnectedComponents probe;
    EXPECT_TRUE(probe.configure(params, w, h, sizing).has_value());
    auto l = std::make_unique<Labelled>(Labelled{std::move(*Arena::create(sizing.used())), {}});
    EXPECT_TRUE(l->cc.configure(params, w, h, l->arena).has_value());
    return l;
}

// The plain definition: every member pixel starts with its own index and takes the smallest index
// among its 8-neighbours until nothing changes; a component is the set sharing a final index.
std::vector<std::int64_t> relaxationLabels(const std::vector<std::uint8_t>& img, int w, int h,
                                           const LabelSet& set) {
    std::vector<std::int64_t> lab(img.size(), -1);
    for (std::size_t i = 0; i < img.size(); ++i) {
        if (set.member[img[i]]) lab[i] = static_cast<std::int64_t>(i);
    }
    for (bool changed = true; changed;) {
        changed = false;
        for (int y = 0; y < h; ++y) {
            for (int x = 0; x < w; ++x) {
                std::int64_t& l = lab[static_cast<std::size_t>(y * w + x)];
                if (l < 0) continue;
                for (int dy = -1; dy <= 1; ++dy) {
                    for (int dx = -1; dx <= 1; ++dx) {
                        const int nx = x + dx, ny = y + dy;
                        if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
                        const std::int64_t n = lab[static_cast<std::size_t>(ny * w + nx)];
                        if (n >= 0 && n < l) {
                            l = n;
                            changed = true;
                        }
                    }
                }
            }
        }
    }
    return lab;
}

TEST(ConnectedComponents, MatchesTheRelaxationDefinitionOnRandomMaps) {
    constexpr int kCcW = 61, kCcH = 37;
    auto l = labelledWith({.maxComponents = 4000, .minArea = 1}, kCcW, kCcH);
    Random rng(7);
    const LabelSet set = LabelSet::of({4, 5});
    for (int round = 0; round < 20; ++round) {
        std::vector<std::uint8_t> img(kCcW * kCcH);
        for (auto& v : img)
            v = static_cast<std::uint8_t>(rng.below(100) < static_cast<std::uint32_t>(30 + round)
                                              ? 4 + rng.below(2)
                                              : rng.below(4));
        auto stats = l->cc.process(ConstLabelView::packed(img.data(), kCcW, kCcH), set);
        ASSERT_TRUE(stats.has_value());
        const auto ref = relaxationLabels(img, kCcW, kCcH, set);
        // Same partition: component k <-> reference index, both ways.
        std::map<std::int64_t, std::uint16_t> toOurs;
        std::map<std::uint16_t, std::int64_t> toRef;
        const auto labels = l->cc.labels();
        std::vector<std::uint32_t> area(stats->components + 1, 0);
        for (int y = 0; y < kCcH; ++y) {
            for (int x = 0; x < kCcW; ++x) {
                const std::int64_t r = ref[static_cast<std::size_t>(y * kCcW + x)];
                const std::uint16_t o = labels.at(x, y);
                if (r < 0) {
                    EXPECT_EQ(o, 0);
                    continue;
                }
                ASSERT_GT(o, 0);
                ASSERT_LE(o, stats->components);
                ++area[o];
                auto [a, newA] = toOurs.emplace(r, o);
                auto [b, newB] = toRef.emplace(o, r);
                EXPECT_EQ(a->second, o);
                EXPECT_EQ(b->second, r);
            }
        }
        EXPECT_EQ(toOurs.size(), stats->components);
        // Numbered by first pixel in raster order, which is the reference's smallest index.
        const auto comps = l->cc.components();
        for (std::size_t k = 0; k + 1 < comps.size(); ++k)
            EXPECT_LT(comps[k].firstPixel, comps[k + 1].firstPixel);
        for (std::size_t k = 0; k < comps.size(); ++k) {
            EXPECT_EQ(comps[k].area, area[k + 1]);
            EXPECT_EQ(toRef[static_cast<std::uint16_t>(k + 1)],
                      static_cast<std::int64_t>(comps[k].firstPixel));
        }
    }
}

TEST(ConnectedComponents, JoinsDiagonalsAndGivesBoxAreaAndCentre) {
    constexpr int kCcW = 8, kCcH = 6;
    // A diagonal of four pixels (one component under 8-connectivity) and a 2x2 block.
    std::vector<std::uint8_t> img(kCcW * kCcH, 0);
    for (int i = 0; i < 4; ++i) img[static_cast<std::size_t>(i * kCcW + i)] = 1;
    for (int y = 3; y < 5; ++y) {
        for (int x = 5; x < 7; ++x) img[static_cast<std::size_t>(y * kCcW + x)] = 1;
    }
    auto l = labelledWith({}, kCcW, kCcH);
    auto stats = l->cc.process(ConstLabelView::packed(img.data(), kCcW, kCcH), LabelSet::nonZero());
    ASSERT_TRUE(stats.has_value());
    ASSERT_EQ(stats->components, 2u);
    const Component& d = l->cc.components()[0];
    EXPECT_EQ(d.area, 4u);
    EXPECT_EQ(d.x0, 0);
    EXPECT_EQ(d.y0, 0);
    EXPECT_EQ(d.x1, 3);
    EXPECT_EQ(d.y1, 3);
    EXPECT_DOUBLE_EQ(d.centreX(), 1.5);
    EXPECT_DOUBLE_EQ(d.centreY(), 1.5);
    const Component& b = l->cc.components()[1];
    EXPECT_EQ(b.area, 4u);
    EXPECT_DOUBLE_EQ(b.centreX(), 5.5);
    EXPECT_DOUBLE_EQ(b.centreY(), 3.5);
    EXPECT_EQ(l->cc.labels().at(6, 4), 2);
}

TEST(ConnectedComponents, DropsSmallAndOverflowingComponentsAndCountsThem) {
    constexpr int kCcW = 20, kCcH = 3;
    // Five separate runs on row 1: lengths 1, 3, 5, 3, 1 at x = 0, 2, 6, 12, 16.
    std::vector<std::uint8_t> img(kCcW * kCcH, 0);
    const int starts[5] = {0, 2, 6, 12, 16};
    const int lengths[5] = {1, 3, 5, 3, 1};
    for (int k = 0; k < 5; ++k) {
        for (int i = 0; i < lengths[k]; ++i)
            img[static_cast<std::size_t>(kCcW + starts[k] + i)] = 9;
    }
    auto l = labelledWith({.maxComponents = 2, .minArea = 2}, kCcW, kCcH);
    auto stats = l->cc.process(ConstLabelView::packed(img.data(), kCcW, kCcH), LabelSet::of({9}));
    ASSERT_TRUE(stats.has_value());
    EXPECT_EQ(stats->components, 2u);       // the runs of 3 and 5
    EXPECT_EQ(stats->droppedSmall, 1u);     // the first single pixel (the table had room)
    EXPECT_EQ(stats->droppedOverflow, 2u);  // the second run of 3 and the last pixel
    EXPECT_EQ(stats->memberPixels, 13u);
    EXPECT_EQ(l->cc.components()[0].area, 3u);
    EXPECT_EQ(l->cc.components()[1].area, 5u);
    EXPECT_EQ(l->cc.labels().at(0, 1), ConnectedComponents::kDropped);
    EXPECT_EQ(l->cc.labels().at(12, 1), ConnectedComponents::kDropped);
    EXPECT_EQ(l->cc.labels().at(7, 1), 2);
}

TEST(ConnectedComponents, ReadsAStridedViewAndRefusesALargerOne) {
    constexpr int kCcW = 10, kCcH = 10;
    std::vector<std::uint8_t> img(kCcW * kCcH, 0);
    img[static_cast<std::size_t>(5 * kCcW + 5)] = 1;
    img[static_cast<std::size_t>(6 * kCcW + 6)] = 1;
    auto l = labelledWith({}, 6, 6);
    // The 5x5 box at (3, 3): the two pixels at (2, 2) and (3, 3) of the view.
    const auto box = ConstLabelView::unchecked(img.data() + 3 * kCcW + 3, 5, 5, kCcW);
    auto stats = l->cc.process(box, LabelSet::nonZero());
    ASSERT_TRUE(stats.has_value());
    ASSERT_EQ(stats->components, 1u);
    EXPECT_EQ(l->cc.components()[0].x0, 2);
    EXPECT_EQ(l->cc.components()[0].y1, 3);
    auto big = l->cc.process(ConstLabelView::packed(img.data(), kCcW, kCcH), LabelSet::nonZero());
    ASSERT_FALSE(big.has_value());
    EXPECT_NE(std::string(big.error().message()).find("larger than the configured 6x6"),
              std::string::npos);
}

TEST(ConnectedComponents, AllocatesNothingPerFrame) {
    constexpr int kCcW = 64, kCcH = 48;
    std::vector<std::uint8_t> img(kCcW * kCcH);
    Random rng(3);
    for (auto& v : img) v = static_cast<std::uint8_t>(rng.below(2));
    auto l = labelledWith({}, kCcW, kCcH);
    ASSERT_TRUE(l->cc.process(ConstLabelView::packed(img.data(), kCcW, kCcH), LabelSet::nonZero())
                    .has_value());
    test::AllocationGuard guard;
    for (int i = 0; i < 50; ++i) {
        ASSERT_TRUE(
            l->cc.process(ConstLabelView::packed(img.data(), kCcW, kCcH), LabelSet::nonZero())
                .has_value());
    }
    EXPECT_EQ(guard.total(), 0u);
}

}  // namespace
}  // namespace pickline::morphology
