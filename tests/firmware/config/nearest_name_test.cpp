#include <gtest/gtest.h>

#include <string_view>

#include "firmware/config/nearest_name.hpp"

namespace pickline {
namespace {

TEST(NearestName, EditDistance) {
    EXPECT_EQ(editDistance("", ""), 0u);
    EXPECT_EQ(editDistance("abc", ""), 3u);
    EXPECT_EQ(editDistance("kitten", "sitting"), 3u);
    EXPECT_EQ(editDistance("source", "sorce"), 1u);
    EXPECT_EQ(editDistance("registraton", "registration"), 1u);
}

TEST(NearestName, FindsTyposAndPrefixes) {
    constexpr std::string_view keys[] = {"min_depth_mm", "max_depth_mm"};
    EXPECT_EQ(nearestName("max_depth", keys), 1u);
    EXPECT_EQ(nearestName("min_deph_mm", keys), 0u);
    EXPECT_EQ(nearestName("max_depth_m", keys), 1u);
}

TEST(NearestName, NothingCloseGivesNone) {
    constexpr std::string_view keys[] = {"source", "replay_dir", "paced"};
    EXPECT_EQ(nearestName("wheel_speed", keys), kNoNearestName);
    EXPECT_EQ(nearestName("x", keys), kNoNearestName);
    EXPECT_EQ(nearestName("anything", {}), kNoNearestName);
}

}  // namespace
}  // namespace pickline
