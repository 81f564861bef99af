#include "algorithms/segmentation/gmm/gmm_segmenter.hpp"

#include <vector>

#include <gtest/gtest.h>

#include "algorithms/core/labels.hpp"
#include "tests/algorithms/segmentation/gmm/gmm_test_model.hpp"
#include "tests/support/alloc_guard.hpp"

namespace pickline::segmentation {
namespace {


GmmSegmenter configured(Arena& arena, int bits, int w, int h) {
    auto model = parseGmmModel(test::kTwoClassModel, "test.gmm");
    EXPECT_TRUE(model.has_value());
    auto seg = GmmSegmenter::create(*model, {.posteriorThreshold = 0.2, .lutBits = bits});
    EXPECT_TRUE(seg.has_value());
    Arena sizing = Arena::sizing();
    EXPECT_TRUE(seg->configure(w, h, sizing).has_value());
    EXPECT_EQ(sizing.used(), std::size_t{1} << (3 * bits));
    EXPECT_TRUE(seg->configure(w, h, arena).has_value());
    return *seg;
}

TEST(GmmSegmenter, EightBitTableIsTheExactClassifier) {
    auto arena = Arena::create(std::size_t{17} << 20);
    ASSERT_TRUE(arena.has_value());
    GmmSegmenter seg = configured(*arena, 8, 4, 4);
    int fruit = 0;
    for (int r = 0; r < 256; r += 3) {
        for (int g = 0; g < 256; g += 5) {
            for (int b = 0; b < 256; b += 7) {
                const Rgb8 c{static_cast<std::uint8_t>(r), static_cast<std::uint8_t>(g), static_cast<std::uint8_t>(b)};
                ASSERT_EQ(seg.classify(c), seg.classifyExact(c)) << r << " " << g << " " << b;
                fruit += seg.classify(c) == kLabelFruit;
            }
        }
    }
    EXPECT_GT(fruit, 0);
}

TEST(GmmSegmenter, SixBitTableAgreesAwayFromTheBoundary) {
    auto arena = Arena::create(std::size_t{1} << 20);
    ASSERT_TRUE(arena.has_value());
    GmmSegmenter seg = configured(*arena, 6, 4, 4);
    EXPECT_EQ(seg.classify({230, 130, 30}), kLabelFruit);
    EXPECT_EQ(seg.classify({40, 80, 30}), kLabelBackground);
    EXPECT_EQ(seg.classify({160, 160, 160}), kLabelBackground);
    int differ = 0, total = 0;
    for (int r = 0; r < 256; r += 2) {
        for (int g = 0; g < 256; g += 2) {
            for (int b = 0; b < 256; b += 2) {
                const Rgb8 c{static_cast<std::uint8_t>(r), static_cast<std::uint8_t>(g), static_cast<std::uint8_t>(b)};
                differ += seg.classify(c) != seg.classifyExact(c);
                ++total;
            }
        }
    }
    EXPECT_LT(differ, total / 100) << differ << " of " << total;
}

TEST(GmmSegmenter, SegmentsAFrameWithoutAllocating) {
    auto arena = Arena::create(std::size_t{1} << 20);
    ASSERT_TRUE(arena.has_value());
    const int w = 64, h = 48;
    GmmSegmenter seg = configured(*arena, 6, w, h);
    std::vector<Rgb8> colour(static_cast<std::size_t>(w * h), Rgb8{40, 80, 30});
    for (int y = 10; y < 20; ++y)
        for (int x = 10; x < 30; ++x) colour[static_cast<std::size_t>(y * w + x)] = Rgb8{230, 130, 30};
    std::vector<std::uint8_t> labels(colour.size(), 9);
    const auto cv = ConstColourView::packed(colour.data(), w, h);
    const auto lv = LabelView::packed(labels.data(), w, h);
    ASSERT_TRUE(seg.segment(cv, lv).has_value());
    pickline::test::AllocationGuard guard;
    for (int i = 0; i < 300; ++i) ASSERT_TRUE(seg.segment(cv, lv).has_value());
    EXPECT_EQ(guard.total(), 0u);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            const bool inside = y >= 10 && y < 20 && x >= 10 && x < 30;
            ASSERT_EQ(labels[static_cast<std::size_t>(y * w + x)], inside ? kLabelFruit : kLabelBackground);
        }
    }
}

TEST(GmmSegmenter, RefusesBadParametersAndSizes) {
    auto model = parseGmmModel(test::kTwoClassModel, "test.gmm");
    ASSERT_TRUE(model.has_value());
    EXPECT_FALSE(GmmSegmenter::create(*model, {.posteriorThreshold = 0.0, .lutBits = 6}).has_value());
    EXPECT_FALSE(GmmSegmenter::create(*model, {.posteriorThreshold = 0.2, .lutBits = 9}).has_value());
    auto arena = Arena::create(std::size_t{1} << 20);
    ASSERT_TRUE(arena.has_value());
    GmmSegmenter seg = configured(*arena, 6, 8, 8);
    std::vector<Rgb8> colour(16 * 16, Rgb8{0, 0, 0});
    std::vector<std::uint8_t> labels(16 * 16);
    EXPECT_FALSE(seg.segment(ConstColourView::packed(colour.data(), 16, 16),
                             LabelView::packed(labels.data(), 16, 16)).has_value());
    EXPECT_FALSE(seg.segment(ConstColourView::packed(colour.data(), 8, 8),
                             LabelView::packed(labels.data(), 4, 4)).has_value());
}

}  // namespace
}  // namespace pickline::segmentation
