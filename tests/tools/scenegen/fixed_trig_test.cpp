#include "tools/scenegen/fixed_trig.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace pickline::scenegen {
namespace {

TEST(FixedTrig, MatchesLibmToNearlyFullPrecision) {
    for (int i = -20000; i <= 20000; ++i) {
        const double a = i * 0.00137;
        EXPECT_NEAR(fixedSin(a), std::sin(a), 4e-15) << a;
        EXPECT_NEAR(fixedCos(a), std::cos(a), 4e-15) << a;
    }
}

TEST(FixedTrig, ExactAtQuadrantsAndSymmetric) {
    EXPECT_EQ(fixedSin(0.0), 0.0);
    EXPECT_EQ(fixedCos(0.0), 1.0);
    EXPECT_NEAR(fixedSin(kPi / 2), 1.0, 1e-16);
    EXPECT_NEAR(fixedCos(kPi), -1.0, 1e-16);
    for (double a : {0.1, 0.7, 1.3, 2.9, 4.4}) {
        EXPECT_EQ(fixedSin(-a), -fixedSin(a));
        EXPECT_EQ(fixedCos(-a), fixedCos(a));
    }
}

}  // namespace
}  // namespace pickline::scenegen
