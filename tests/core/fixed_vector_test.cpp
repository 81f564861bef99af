#include "algorithms/core/fixed_vector.hpp"

#include <array>

#include <gtest/gtest.h>

namespace pickline {
namespace {

TEST(FixedVector, RefusesPastCapacityAndCounts) {
    std::array<int, 3> storage{};
    FixedVector<int> v(storage);
    EXPECT_TRUE(v.push_back(1));
    EXPECT_TRUE(v.push_back(2));
    EXPECT_TRUE(v.push_back(3));
    EXPECT_TRUE(v.full());
    EXPECT_FALSE(v.push_back(4));
    EXPECT_FALSE(v.push_back(5));
    EXPECT_EQ(v.size(), 3u);
    EXPECT_EQ(v.overflowCount(), 2u);
    EXPECT_EQ(v.back(), 3);
    v.clear();
    EXPECT_TRUE(v.empty());
    EXPECT_EQ(v.overflowCount(), 0u);
}

TEST(FixedVector, TruncateNeverGrows) {
    std::array<int, 4> storage{};
    FixedVector<int> v(storage);
    v.push_back(1);
    v.push_back(2);
    v.truncate(5);
    EXPECT_EQ(v.size(), 2u);
    v.truncate(1);
    EXPECT_EQ(v.size(), 1u);
    v.pop_back();
    v.pop_back();
    EXPECT_TRUE(v.empty());
}

TEST(FixedVector, DefaultHasNoRoom) {
    FixedVector<int> v;
    EXPECT_FALSE(v.push_back(1));
    EXPECT_EQ(v.capacity(), 0u);
}

}  // namespace
}  // namespace pickline
