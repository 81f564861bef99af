#include "tools/evaluate/statistics.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace pickline {
namespace {

TEST(Statistics, MedianOfOddAndEvenSamples) {
    EXPECT_DOUBLE_EQ(median({3.0, 1.0, 2.0}), 2.0);
    EXPECT_DOUBLE_EQ(median({4.0, 1.0, 3.0, 2.0}), 2.5);
    EXPECT_TRUE(std::isnan(median({})));
}

TEST(Statistics, MedeAndMedadAsCitrusEquations8And9) {
    // e = {-1, 2, 3, 7, 9}: MEDE = 3; |e - 3| = {4, 1, 0, 4, 6}: MEDAD = 4.
    const Summary s = summarize({7.0, -1.0, 3.0, 9.0, 2.0});
    EXPECT_EQ(s.count, 5u);
    EXPECT_DOUBLE_EQ(s.median, 3.0);
    EXPECT_DOUBLE_EQ(s.medad, 4.0);
    EXPECT_DOUBLE_EQ(s.mean, 4.0);
    EXPECT_DOUBLE_EQ(s.min, -1.0);
    EXPECT_DOUBLE_EQ(s.max, 9.0);
    // Population variance: (25 + 4 + 1 + 9 + 25) / 5 = 12.8.
    EXPECT_DOUBLE_EQ(s.std, std::sqrt(12.8));
}

TEST(Statistics, EmptySampleIsUndefined) {
    const Summary s = summarize({});
    EXPECT_EQ(s.count, 0u);
    EXPECT_TRUE(std::isnan(s.median));
    EXPECT_TRUE(std::isnan(s.medad));
    EXPECT_TRUE(std::isnan(s.std));
}

TEST(Statistics, NearestRankPercentile) {
    std::vector<double> v;
    for (int i = 1; i <= 200; ++i) v.push_back(static_cast<double>(i));
    EXPECT_DOUBLE_EQ(percentileNearestRank(v, 0.99), 198.0);  // ceil(198) = 198th
    EXPECT_DOUBLE_EQ(percentileNearestRank({5.0}, 0.99), 5.0);
    EXPECT_DOUBLE_EQ(percentileNearestRank({1.0, 2.0, 3.0}, 0.99), 3.0);
}

}  // namespace
}  // namespace pickline
