#include "algorithms/segmentation/label_instances.hpp"

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/alloc_guard.hpp"

namespace pickline::segmentation {
namespace {

constexpr int kLiW = 40, kLiH = 30;

struct Source {
    Arena arena;
    LabelInstances source;
};

std::unique_ptr<Source> sourceWith(const LabelInstancesParams& params) {
    Arena sizing = Arena::sizing();
    LabelInstances probe(params);
    EXPECT_TRUE(probe.configure(kLiW, kLiH, sizing).has_value());
    auto s = std::make_unique<Source>(
        Source{std::move(*Arena::create(sizing.used())), LabelInstances(params)});
    EXPECT_TRUE(s->source.configure(kLiW, kLiH, s->arena).has_value());
    return s;
}

void box(std::vector<std::uint8_t>& labels, int x0, int y0, int x1, int y1, std::uint8_t v) {
    for (int y = y0; y <= y1; ++y) {
        for (int x = x0; x <= x1; ++x) labels[static_cast<std::size_t>(y * kLiW + x)] = v;
    }
}

TEST(LabelInstances, SplitsBunchesWithTheirForksAndForksApart) {
    std::vector<std::uint8_t> labels(kLiW * kLiH, kLabelBackground);
    box(labels, 2, 2, 11, 21, kLabelBunch);            // bunch A, 10 x 20
    box(labels, 4, 8, 9, 11, kLabelStemBifurcation);   // its fork, 6 x 4, inside A
    box(labels, 20, 5, 35, 25, kLabelBunch);           // bunch B
    box(labels, 26, 5, 29, 8, kLabelStemBifurcation);  // fork on B's top edge
    box(labels, 37, 0, 39, 1, kLabelFruit);            // another class: ignored
    LabelInstancesParams params;
    params.minBunchArea = 10;
    params.minForkArea = 4;
    auto s = sourceWith(params);
    auto inst =
        s->source.process(ConstColourView{}, ConstLabelView::packed(labels.data(), kLiW, kLiH));
    ASSERT_TRUE(inst.has_value()) << inst.error().message();
    ASSERT_EQ(inst->bunches.size(), 2u);
    ASSERT_EQ(inst->forks.size(), 2u);
    EXPECT_EQ(inst->dropped, 0u);
    const InstanceMask& a = inst->bunches[0];
    // The fork's pixels belong to the bunch: no hole where it is.
    EXPECT_EQ(a.area, 200u);
    EXPECT_EQ(a.x0, 2);
    EXPECT_EQ(a.y0, 2);
    EXPECT_EQ(a.x1(), 11);
    EXPECT_EQ(a.y1(), 21);
    EXPECT_FLOAT_EQ(a.centreX_px, 6.5f);
    EXPECT_FLOAT_EQ(a.centreY_px, 11.5f);
    EXPECT_TRUE(a.contains(6, 9));
    EXPECT_FALSE(a.contains(25, 10));
    EXPECT_FALSE(a.contains(-1, 5));
    // Numbered in raster order of their first pixels: B's fork (row 5) before A's (row 8).
    const InstanceMask& fa = inst->forks[1];
    EXPECT_EQ(fa.area, 24u);
    EXPECT_FLOAT_EQ(fa.centreX_px, 6.5f);
    EXPECT_FLOAT_EQ(fa.centreY_px, 9.5f);
    EXPECT_TRUE(fa.contains(4, 8));
    EXPECT_FALSE(fa.contains(3, 8));
    EXPECT_EQ(inst->forks[0].area, 16u);
    EXPECT_TRUE(inst->bunches[1].contains(27, 6));
    EXPECT_FALSE(inst->bunches[1].contains(38, 1));
}

TEST(LabelInstances, DropsSmallPiecesAndRefusesAMissingOrWrongSizedMap) {
    std::vector<std::uint8_t> labels(kLiW * kLiH, kLabelBackground);
    box(labels, 2, 2, 11, 21, kLabelBunch);
    box(labels, 30, 3, 31, 3, kLabelBunch);              // 2 px: noise
    box(labels, 30, 20, 30, 20, kLabelStemBifurcation);  // 1 px: a bunch and a fork too small
    auto s = sourceWith({});
    auto inst =
        s->source.process(ConstColourView{}, ConstLabelView::packed(labels.data(), kLiW, kLiH));
    ASSERT_TRUE(inst.has_value());
    EXPECT_EQ(inst->bunches.size(), 1u);
    EXPECT_EQ(inst->forks.size(), 0u);
    EXPECT_EQ(inst->dropped, 3u);

    auto none = s->source.process(ConstColourView{}, ConstLabelView{});
    ASSERT_FALSE(none.has_value());
    EXPECT_NE(std::string(none.error().message()).find("need a label map"), std::string::npos);
    auto wrong =
        s->source.process(ConstColourView{}, ConstLabelView::packed(labels.data(), kLiW - 1, kLiH));
    ASSERT_FALSE(wrong.has_value());
    EXPECT_NE(std::string(wrong.error().message()).find("label map 40x30 expected, got 39x30"),
              std::string::npos);
}

TEST(LabelInstances, AllocatesNothingPerFrame) {
    std::vector<std::uint8_t> labels(kLiW * kLiH, kLabelBackground);
    box(labels, 2, 2, 11, 21, kLabelBunch);
    box(labels, 4, 8, 9, 11, kLabelStemBifurcation);
    auto s = sourceWith({});
    const auto view = ConstLabelView::packed(labels.data(), kLiW, kLiH);
    ASSERT_TRUE(s->source.process(ConstColourView{}, view).has_value());
    test::AllocationGuard guard;
    for (int i = 0; i < 100; ++i)
        ASSERT_TRUE(s->source.process(ConstColourView{}, view).has_value());
    EXPECT_EQ(guard.total(), 0u);
}

}  // namespace
}  // namespace pickline::segmentation
