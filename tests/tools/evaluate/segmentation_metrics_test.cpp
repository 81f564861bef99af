#include "tools/evaluate/segmentation_metrics.hpp"

#include <cmath>
#include <cstring>
#include <vector>

#include <gtest/gtest.h>

namespace pickline {
namespace {

ConstLabelView view(const std::vector<std::uint8_t>& pixels, int width) {
    return ConstLabelView::packed(pixels.data(), width,
                                  static_cast<int>(pixels.size()) / width);
}

TEST(SegmentationMetrics, HandMadeMapsGiveEquation6) {
    // 4x2. Truth:  0 0 1 1 / 2 2 3 3   (leaf 3 counts as background)
    //      Pred:   0 1 1 1 / 2 0 0 3
    const std::vector<std::uint8_t> truth = {0, 0, 1, 1, 2, 2, 3, 3};
    const std::vector<std::uint8_t> pred = {0, 1, 1, 1, 2, 0, 0, 3};
    SegmentationScorer scorer;
    ASSERT_TRUE(scorer.add(view(truth, 4), view(pred, 4), "frame 0"));
    const SegmentationReport r = scorer.report();
    // Background: truth {0,1,6,7}, pred {0,5,6,7}: hit {0,6,7} = 3, union 5.
    EXPECT_DOUBLE_EQ(r.iou[kLabelBackground], 3.0 / 5.0);
    // Fruit: truth {2,3}, pred {1,2,3}: 2 / 3.  Twig: truth {4,5}, pred {4}: 1 / 2.
    EXPECT_DOUBLE_EQ(r.iou[kLabelFruit], 2.0 / 3.0);
    EXPECT_DOUBLE_EQ(r.iou[kLabelTwig], 1.0 / 2.0);
    EXPECT_TRUE(std::isnan(r.iou[kLabelLeaf]));
    EXPECT_TRUE(std::isnan(r.iou[kLabelBunch]));  // never occurs: left out of the mean
    EXPECT_DOUBLE_EQ(r.miou, (3.0 / 5.0 + 2.0 / 3.0 + 1.0 / 2.0) / 3.0);
    EXPECT_DOUBLE_EQ(r.miouForeground, (2.0 / 3.0 + 1.0 / 2.0) / 2.0);
    EXPECT_DOUBLE_EQ(r.pixelAccuracy, 6.0 / 8.0);
    EXPECT_EQ(r.confusion[kLabelTwig][kLabelBackground], 1u);
}

TEST(SegmentationMetrics, SumsConfusionOverFramesBeforeDividing) {
    // Frame A: fruit perfect (1 px); frame B: fruit 1 px predicted as background, 0 hits.
    // Per-frame IoUs would average to 0.5; the dataset IoU is 1 / 2.
    SegmentationScorer scorer;
    const std::vector<std::uint8_t> a = {1, 0};
    const std::vector<std::uint8_t> bTruth = {1, 0};
    const std::vector<std::uint8_t> bPred = {0, 0};
    ASSERT_TRUE(scorer.add(view(a, 2), view(a, 2), "a"));
    ASSERT_TRUE(scorer.add(view(bTruth, 2), view(bPred, 2), "b"));
    const SegmentationReport r = scorer.report();
    EXPECT_DOUBLE_EQ(r.iou[kLabelFruit], 0.5);
    EXPECT_DOUBLE_EQ(r.iou[kLabelBackground], 2.0 / 3.0);
    EXPECT_EQ(r.frames, 2u);
}

TEST(SegmentationMetrics, SizeMismatchAndBadLabelsAreErrors) {
    SegmentationScorer scorer;
    const std::vector<std::uint8_t> four = {0, 1, 2, 0};
    const std::vector<std::uint8_t> two = {0, 1};
    auto size = scorer.add(view(four, 2), view(two, 2), "frames/000003.labels.png");
    ASSERT_FALSE(size);
    EXPECT_NE(std::strstr(size.error().message(), "frames/000003.labels.png"), nullptr);
    const std::vector<std::uint8_t> bad = {0, 9, 2, 0};
    auto label = scorer.add(view(four, 2), view(bad, 2), "frame 7");
    ASSERT_FALSE(label);
    EXPECT_NE(std::strstr(label.error().message(), "9 (predicted)"), nullptr)
        << label.error().message();
    EXPECT_EQ(scorer.report().frames, 0u);
}

}  // namespace
}  // namespace pickline
