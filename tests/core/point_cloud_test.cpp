#include "algorithms/core/point_cloud.hpp"

#include <cstdint>

#include <gtest/gtest.h>

namespace pickline {
namespace {

TEST(PointCloud, FixedCapacityFromArena) {
    auto arena = Arena::create(1 << 12);
    ASSERT_TRUE(arena);
    auto cloud = PointCloud::create(*arena, 2, "cloud");
    ASSERT_TRUE(cloud) << cloud.error().message();
    EXPECT_TRUE(cloud->push(1.f, 2.f, 3.f, 7));
    EXPECT_TRUE(cloud->push(4.f, 5.f, 6.f, 8));
    EXPECT_FALSE(cloud->push(7.f, 8.f, 9.f, 9));
    EXPECT_EQ(cloud->size(), 2u);
    EXPECT_EQ(cloud->overflowCount(), 1u);
    EXPECT_EQ(cloud->y()[1], 5.f);
    EXPECT_EQ(cloud->pixel()[0], 7u);
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(cloud->x()) % 16, 0u);
}

TEST(PointCloud, TooLargeForArenaIsAnError) {
    auto arena = Arena::create(256);
    ASSERT_TRUE(arena);
    auto cloud = PointCloud::create(*arena, 1000, "skeleton points");
    ASSERT_FALSE(cloud);
    EXPECT_EQ(cloud.error().code(), ErrorCode::kCapacity);
    EXPECT_FALSE(PointCloud::create(*arena, 0, "empty"));
}

}  // namespace
}  // namespace pickline
