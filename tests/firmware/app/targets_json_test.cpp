#include "firmware/app/targets_json.hpp"

#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

namespace pickline {
namespace {

class TargetsJsonTest : public ::testing::Test {
protected:
    void SetUp() override {
        auto a = Arena::create(1 << 16);
        ASSERT_TRUE(a);
        arena_ = std::make_unique<Arena>(std::move(*a));
        ASSERT_TRUE(targets_.lines.configure(4, *arena_, "lines"));
        ASSERT_TRUE(targets_.fruits.configure(4, *arena_, "fruits"));
        ASSERT_TRUE(targets_.bunches.configure(4, *arena_, "bunches"));
    }
    std::string format(const TargetsLine& line) {
        TextBuffer out(buffer_, sizeof buffer_);
        EXPECT_TRUE(formatTargetsLine(out, line));
        return std::string(out.data(), out.size());
    }

    std::unique_ptr<Arena> arena_;
    FrameTargets targets_;
    StageTimer stages_;
    char buffer_[4096];
};

TEST_F(TargetsJsonTest, OkLineWithoutTargetLists) {
    stages_.record("capture", 12);
    stages_.record("depth_stats", 3);
    TargetsLine line;
    line.frameId = 3;
    line.t_us = 100000;
    line.profile = "inspect";
    line.targets = &targets_;
    line.stages = &stages_;
    EXPECT_EQ(format(line), "{\"frame\": 3, \"t_us\": 100000, \"profile\": \"inspect\", \"status\": \"ok\", "
                            "\"stage_us\": {\"capture\": 12, \"depth_stats\": 3}}\n");
}

TEST_F(TargetsJsonTest, EveryListAsTheReplayFormatShowsIt) {
    PickingLine l;
    l.clusterId = 0;
    l.p0_mm = {1.0f, 2.0f, 3.0f};
    l.p1_mm = {4.5f, -6.25f, 700.125f};
    l.pickingPoint_mm = {2.75f, -2.125f, 351.5f};
    l.direction = {0.6f, 0.8f, 0.0f};
    l.confidence = 0.81f;
    l.support = 143;
    ASSERT_TRUE(targets_.lines.push(l));
    FruitPose f;
    f.id = 7;
    f.centre_mm = {10.0f, 20.0f, 800.0f};
    f.radius_mm = 17.0f;
    f.approach = {0.0f, -1.0f, 0.0f};
    f.branchId = 0;
    f.confidence = 0.93f;
    ASSERT_TRUE(targets_.fruits.push(f));
    BunchTarget b;
    b.id = 0;
    b.boxMin_mm = {-50.0f, -40.0f, 700.0f};
    b.boxMax_mm = {50.0f, 40.0f, 780.0f};
    b.fruitCount = 12;
    b.order = 0;
    b.approach_mm = {0.0f, 0.0f, 600.0f};
    ASSERT_TRUE(targets_.bunches.push(b));
    stages_.record("total", 5);
    TargetsLine line;
    line.profile = "litchi_branch";
    line.targets = &targets_;
    line.outputs = kTargetLines | kTargetFruits | kTargetBunches;
    line.stages = &stages_;
    EXPECT_EQ(format(line),
              "{\"frame\": 0, \"t_us\": 0, \"profile\": \"litchi_branch\", \"status\": \"ok\", "
              "\"lines\": [{\"id\": 0, \"p0_mm\": [1.000, 2.000, 3.000], \"p1_mm\": [4.500, -6.250, 700.125], "
              "\"picking_point_mm\": [2.750, -2.125, 351.500], \"direction\": [0.600000, 0.800000, 0.000000], "
              "\"confidence\": 0.8100, \"support\": 143}], "
              "\"fruits\": [{\"id\": 7, \"centre_mm\": [10.000, 20.000, 800.000], \"radius_mm\": 17.000, "
              "\"pose\": [0.000000, -1.000000, 0.000000], \"branch\": 0, \"confidence\": 0.9300}], "
              "\"bunches\": [{\"id\": 0, \"box_min_mm\": [-50.000, -40.000, 700.000], "
              "\"box_max_mm\": [50.000, 40.000, 780.000], \"fruit_count\": 12, \"order\": 0, "
              "\"approach_mm\": [0.000, 0.000, 600.000]}], \"stage_us\": {\"total\": 5}}\n");
}

TEST_F(TargetsJsonTest, ErrorLineEscapesItsMessageAndKeepsEmptyLists) {
    stages_.record("capture", 1);
    TargetsLine line;
    line.frameId = 2;
    line.t_us = 66666;
    line.profile = "litchi_branch";
    line.error = "frame 2: \"a\\b\"\n\x01";
    line.targets = &targets_;
    line.outputs = kTargetLines;
    line.stages = &stages_;
    EXPECT_EQ(format(line),
              "{\"frame\": 2, \"t_us\": 66666, \"profile\": \"litchi_branch\", \"status\": \"error\", "
              "\"error\": \"frame 2: \\\"a\\\\b\\\"\\n\\u0001\", \"lines\": [], \"stage_us\": {\"capture\": 1}}\n");
}

TEST_F(TargetsJsonTest, NonFiniteNumbersBecomeNull) {
    PickingLine l;
    l.clusterId = 4;
    l.confidence = std::numeric_limits<float>::quiet_NaN();
    l.p0_mm = {std::numeric_limits<float>::infinity(), -0.0f, 0.0f};
    ASSERT_TRUE(targets_.lines.push(l));
    TargetsLine line;
    line.targets = &targets_;
    line.outputs = kTargetLines;
    const std::string s = format(line);
    EXPECT_NE(s.find("\"p0_mm\": [null, 0.000, 0.000]"), std::string::npos) << s;
    EXPECT_NE(s.find("\"confidence\": null"), std::string::npos) << s;
}

TEST_F(TargetsJsonTest, TooSmallABufferIsReportedNotOverrun) {
    char small[40];
    small[39] = 'X';
    TextBuffer out(small, 39);
    TargetsLine line;
    line.profile = "inspect";
    EXPECT_FALSE(formatTargetsLine(out, line));
    EXPECT_LT(out.size(), 39u);
    EXPECT_EQ(small[39], 'X');
}

TEST(TargetList, BoundedAndCounted) {
    auto a = Arena::create(4096);
    ASSERT_TRUE(a);
    TargetList<FruitPose> list;
    ASSERT_TRUE(list.configure(2, *a, "fruits"));
    FruitPose f;
    EXPECT_TRUE(list.push(f));
    EXPECT_TRUE(list.push(f));
    EXPECT_FALSE(list.push(f));
    EXPECT_EQ(list.size(), 2u);
    EXPECT_EQ(list.overflowCount(), 1u);
    list.clear();
    EXPECT_EQ(list.size(), 0u);
    EXPECT_EQ(list.overflowCount(), 0u);
}

}  // namespace
}  // namespace pickline
