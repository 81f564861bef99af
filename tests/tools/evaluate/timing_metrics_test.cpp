#include "tools/evaluate/timing_metrics.hpp"

#include <gtest/gtest.h>

namespace pickline {
namespace {

TEST(TimingMetrics, StagesFromTargetsWithTotal) {
    std::vector<TargetsFrame> frames(4);
    const double seg[] = {100, 300, 200, 400};
    for (std::size_t i = 0; i < frames.size(); ++i) {
        frames[i].stage_us = {{"registration", 10.0}, {"segmentation", seg[i]}};
    }
    frames.emplace_back();  // a line without stage_us is not a zero sample
    const TimingReport r = timingFromTargets(frames);
    ASSERT_EQ(r.stages.size(), 3u);
    EXPECT_EQ(r.stages[0].name, "registration");
    EXPECT_EQ(r.stages[1].name, "segmentation");
    EXPECT_EQ(r.stages[1].us.count, 4u);
    EXPECT_DOUBLE_EQ(r.stages[1].us.min, 100.0);
    EXPECT_DOUBLE_EQ(r.stages[1].us.median, 250.0);
    EXPECT_DOUBLE_EQ(r.stages[1].us.p99, 400.0);
    EXPECT_DOUBLE_EQ(r.stages[1].us.max, 400.0);
    EXPECT_EQ(r.stages[2].name, "total");
    EXPECT_DOUBLE_EQ(r.stages[2].us.median, 260.0);
}

TEST(TimingMetrics, TheFirmwaresOwnTotalIsKeptNotSummedAgain) {
    std::vector<TargetsFrame> frames(2);
    frames[0].stage_us = {{"capture", 50.0}, {"lines", 5.0}, {"total", 60.0}};
    frames[1].stage_us = {{"capture", 70.0}, {"lines", 5.0}, {"total", 80.0}};
    const TimingReport r = timingFromTargets(frames);
    ASSERT_EQ(r.stages.size(), 3u);
    EXPECT_EQ(r.stages[2].name, "total");
    EXPECT_DOUBLE_EQ(r.stages[2].us.max, 80.0);
}

TEST(TimingMetrics, ReadsTheFirmwareProfile) {
    auto p = parseProfile(R"({ "stages": { "segmentation": { "count": 10, "min_us": 1,
        "median_us": 2, "p99_us": 3, "max_us": 4 } },
        "frames": { "captured": 12, "processed": 10, "errors": 1, "dropped": 1 } })",
                          "profile.json");
    ASSERT_TRUE(p) << p.error().message();
    ASSERT_EQ(p->stages.size(), 1u);
    EXPECT_EQ(p->stages[0].count, 10);
    EXPECT_DOUBLE_EQ(p->stages[0].p99_us, 3.0);
    EXPECT_EQ(p->dropped, 1);
    auto bad = parseProfile(R"({ "stages": { "seg": { "count": 1, "min_us": 1,
        "median_us": 2, "max_us": 4 } }, "frames": {} })",
                            "profile.json");
    ASSERT_FALSE(bad);
    EXPECT_STREQ(bad.error().message(), "profile.json: stages.seg.p99_us: missing");
}

}  // namespace
}  // namespace pickline
