#include "firmware/app/profiles/inspect_profile.hpp"

#include <algorithm>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/alloc_guard.hpp"

namespace pickline {
namespace {

class InspectProfileTest : public ::testing::Test {
protected:
    static constexpr int kCw = 20, kCh = 10, kDw = 16, kDh = 8;

    void SetUp() override {
        calibration_.colour.intrinsics = {kCw, kCh, 20.0, 20.0, 9.5, 4.5, {}};
        calibration_.depth.intrinsics = {kDw, kDh, 15.0, 15.0, 7.5, 3.5, {}};
        configure();
        depth_.resize(kDw * kDh);
        labels_.resize(kCw * kCh);
        frame_.depth = DepthView::packed(depth_.data(), kDw, kDh);
        for (std::size_t i = 0; i < depth_.size(); ++i) {
            // holes, near, far, and in-range values 550 + 7 i
            depth_[i] = static_cast<std::uint16_t>(i % 5 == 0 ? 0 : i % 7 == 0 ? 400 : i % 11 == 0 ? 1300 : 550 + 7 * i);
        }
        for (std::size_t i = 0; i < labels_.size(); ++i) labels_[i] = static_cast<std::uint8_t>(i % 9 == 0 ? 200 : i % 4);
    }
    void configure() {
        Arena sizing = Arena::sizing();
        ASSERT_TRUE(profile_.configure(config_, calibration_, sizing));
        auto a = Arena::create(sizing.used());
        ASSERT_TRUE(a);
        arena_ = std::make_unique<Arena>(std::move(*a));
        ASSERT_TRUE(profile_.configure(config_, calibration_, *arena_));
    }
    Status run(ConstLabelView labels) {
        targets_.clear();
        timer_.reset();
        return profile_.process(frame_, labels, targets_, timer_);
    }

    Config config_;
    Calibration calibration_;
    InspectProfile profile_;
    std::unique_ptr<Arena> arena_;
    std::vector<std::uint16_t> depth_;
    std::vector<std::uint8_t> labels_;
    RgbdFrame frame_;
    FrameTargets targets_;
    StageTimer timer_;
};

TEST_F(InspectProfileTest, DepthFiguresMatchABruteForceCount) {
    ASSERT_TRUE(run(ConstLabelView()));
    std::vector<int> inRange;
    int valid = 0;
    for (std::uint16_t d : depth_) {
        valid += d != 0;
        if (d >= 550 && d <= 1200) inRange.push_back(d);
    }
    std::sort(inRange.begin(), inRange.end());
    const InspectStats& s = profile_.stats();
    EXPECT_EQ(s.depthPixels, depth_.size());
    EXPECT_EQ(s.validPixels, static_cast<std::uint64_t>(valid));
    ASSERT_EQ(s.inRangePixels, inRange.size());
    ASSERT_FALSE(inRange.empty());
    EXPECT_EQ(s.min_mm, inRange.front());
    EXPECT_EQ(s.max_mm, inRange.back());
    EXPECT_EQ(s.median_mm, inRange[(inRange.size() + 1) / 2 - 1]);
    EXPECT_EQ(s.labelPixels, 0u);
    ASSERT_EQ(timer_.count(), 1);
    EXPECT_STREQ(timer_.name(0), "depth_stats");
    const std::string summary = targets_.summary;
    EXPECT_NE(summary.find("depth valid"), std::string::npos) << summary;
    EXPECT_EQ(summary.find("labels"), std::string::npos) << summary;
}

TEST_F(InspectProfileTest, LabelHistogramCountsEveryClass) {
    ASSERT_TRUE(run(ConstLabelView::packed(labels_.data(), kCw, kCh)));
    std::uint64_t want[kLabelCount + 1] = {};
    for (std::uint8_t l : labels_) ++want[l < kLabelCount ? l : kLabelCount];
    const InspectStats& s = profile_.stats();
    EXPECT_EQ(s.labelPixels, labels_.size());
    for (int i = 0; i <= kLabelCount; ++i) EXPECT_EQ(s.labelCounts[i], want[i]) << i;
    const std::string summary = targets_.summary;
    EXPECT_NE(summary.find("background"), std::string::npos) << summary;
    EXPECT_NE(summary.find("other"), std::string::npos) << summary;
    EXPECT_EQ(timer_.count(), 2);
}

TEST_F(InspectProfileTest, DepthUnitAndWorkingRangeComeFromCalibrationAndConfig) {
    calibration_.depth.depthUnit_mm = 0.5;  // counts are half-millimetres
    config_.registration.minDepth_mm = 300.0;
    config_.registration.maxDepth_mm = 500.0;
    configure();
    ASSERT_TRUE(run(ConstLabelView()));
    int inRange = 0;
    for (std::uint16_t d : depth_) inRange += d >= 600 && d <= 1000;
    EXPECT_EQ(profile_.stats().inRangePixels, static_cast<std::uint64_t>(inRange));
    EXPECT_GE(profile_.stats().min_mm, 300.0);
    EXPECT_LE(profile_.stats().max_mm, 500.0);
}

TEST_F(InspectProfileTest, WrongSizesAreErrors) {
    std::vector<std::uint16_t> small(4);
    frame_.depth = DepthView::packed(small.data(), 2, 2);
    auto s = run(ConstLabelView());
    ASSERT_FALSE(s);
    EXPECT_NE(std::string(s.error().message()).find("depth frame 16x8 expected, got 2x2"), std::string::npos);
    frame_.depth = DepthView::packed(depth_.data(), kDw, kDh);
    EXPECT_FALSE(run(ConstLabelView::packed(labels_.data(), kCw / 2, kCh)));
    config_.registration.minDepth_mm = 900.0;
    config_.registration.maxDepth_mm = 800.0;
    Arena sizing = Arena::sizing();
    EXPECT_FALSE(profile_.configure(config_, calibration_, sizing));
}

TEST_F(InspectProfileTest, ProcessAllocatesNothing) {
    ASSERT_TRUE(run(ConstLabelView::packed(labels_.data(), kCw, kCh)));
    test::AllocationGuard guard;
    for (int i = 0; i < 300; ++i) {
        ASSERT_TRUE(run(ConstLabelView::packed(labels_.data(), kCw, kCh)));
    }
    EXPECT_EQ(guard.total(), 0u);
}

}  // namespace
}  // namespace pickline
