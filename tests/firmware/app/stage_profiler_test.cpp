#include "firmware/app/stage_profiler.hpp"

#include <cmath>
#include <cstring>
#include <string>

#include <gtest/gtest.h>

namespace pickline {
namespace {

class StageProfilerTest : public ::testing::Test {
protected:
    void SetUp() override {
        Arena sizing = Arena::sizing();
        ASSERT_TRUE(profiler_.configure(sizing));
        auto a = Arena::create(sizing.used());
        ASSERT_TRUE(a);
        arena_ = std::make_unique<Arena>(std::move(*a));
        ASSERT_TRUE(profiler_.configure(*arena_));
    }
    std::unique_ptr<Arena> arena_;
    StageProfiler profiler_;
};

TEST_F(StageProfilerTest, ExactStatisticsForSmallValues) {
    for (int v = 100; v >= 1; --v) profiler_.add("decode", v);  // order must not matter
    ASSERT_EQ(profiler_.stageCount(), 1);
    const StageStats s = profiler_.stats(0);
    EXPECT_STREQ(s.name, "decode");
    EXPECT_EQ(s.count, 100u);
    EXPECT_EQ(s.min_us, 1);
    EXPECT_EQ(s.median_us, 50);  // nearest rank: the 50th of 100
    EXPECT_EQ(s.p99_us, 99);
    EXPECT_EQ(s.max_us, 100);
}

TEST_F(StageProfilerTest, OneSampleAndSkewedSamples) {
    profiler_.add("a", 7);
    for (int i = 0; i < 9; ++i) profiler_.add("b", 10);
    profiler_.add("b", 500);
    const StageStats a = profiler_.stats(0);
    EXPECT_EQ(a.min_us, 7);
    EXPECT_EQ(a.median_us, 7);
    EXPECT_EQ(a.p99_us, 7);
    const StageStats b = profiler_.stats(1);
    EXPECT_EQ(b.median_us, 10);
    EXPECT_EQ(b.p99_us, 500);  // ceil(0.99 * 10) = 10th sample
    EXPECT_EQ(b.max_us, 500);
}

TEST_F(StageProfilerTest, LargeValuesWithinTheBucketResolution) {
    // 1000 samples 20000 + 37 i µs: the true median is the 500th, 20000 + 37 * 499.
    for (int i = 0; i < 1000; ++i) profiler_.add("dnn", 20000 + 37 * i);
    const StageStats s = profiler_.stats(0);
    const double trueMedian = 20000.0 + 37.0 * 499.0;
    const double trueP99 = 20000.0 + 37.0 * 989.0;
    EXPECT_LE(std::fabs(static_cast<double>(s.median_us) - trueMedian), trueMedian / 64.0);
    EXPECT_LE(std::fabs(static_cast<double>(s.p99_us) - trueP99), trueP99 / 64.0);
    EXPECT_EQ(s.min_us, 20000);
    EXPECT_EQ(s.max_us, 20000 + 37 * 999);
}

TEST_F(StageProfilerTest, BucketsCoverEveryValueOnce) {
    const std::int64_t probes[] = {0, 1, 1023, 1024, 1025, 2047, 2048, 123456, 99999999,
                                   std::int64_t{1} << 40, INT64_MAX};
    for (std::int64_t v : probes) {
        const std::size_t b = StageProfiler::bucketOf(v);
        ASSERT_LT(b, StageProfiler::kBuckets) << v;
        EXPECT_LE(StageProfiler::bucketLow(b), v) << v;
        EXPECT_GT(StageProfiler::bucketLow(b) + (StageProfiler::bucketWidth(b) - 1), v - 1) << v;
    }
    for (std::size_t b = 1; b < StageProfiler::kBuckets; ++b) {
        ASSERT_EQ(StageProfiler::bucketLow(b), StageProfiler::bucketLow(b - 1) + StageProfiler::bucketWidth(b - 1))
            << b;
    }
    EXPECT_EQ(StageProfiler::bucketOf(-5), 0u);
}

TEST_F(StageProfilerTest, StagesFromATimerAndOverflow) {
    StageTimer t;
    t.record("capture", 5);
    t.record("depth_stats", 2);
    profiler_.add(t);
    profiler_.add(t);
    EXPECT_EQ(profiler_.stageCount(), 2);
    EXPECT_EQ(profiler_.stats(1).count, 2u);
    static char names[StageProfiler::kMaxStages][16];
    for (int i = 0; i < StageProfiler::kMaxStages; ++i) {
        std::snprintf(names[i], sizeof names[i], "s%d", i);
        profiler_.add(names[i], 1);
    }
    EXPECT_EQ(profiler_.stageCount(), StageProfiler::kMaxStages);
    EXPECT_GT(profiler_.overflow(), 0u);
}

TEST_F(StageProfilerTest, JsonLayout) {
    profiler_.add("capture", 10);
    profiler_.add("capture", 30);
    profiler_.add("total", 40);
    FrameCounts n;
    n.captured = 3;
    n.processed = 2;
    n.errors = 1;
    n.dropped = 1;
    char out[512];
    const std::size_t len = profiler_.formatJson(out, sizeof out, n);
    ASSERT_GT(len, 0u);
    EXPECT_EQ(std::string(out, len),
              "{\"stages\": {\"capture\": {\"count\": 2, \"min_us\": 10, \"median_us\": 10, \"p99_us\": 30, "
              "\"max_us\": 30}, \"total\": {\"count\": 1, \"min_us\": 40, \"median_us\": 40, \"p99_us\": 40, "
              "\"max_us\": 40}}, \"frames\": {\"captured\": 3, \"processed\": 2, \"errors\": 1, \"dropped\": 1}}\n");
    EXPECT_EQ(profiler_.formatJson(out, 20, n), 0u);
}

}  // namespace
}  // namespace pickline
