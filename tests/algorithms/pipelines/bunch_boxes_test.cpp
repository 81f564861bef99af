#include "algorithms/pipelines/bunch_survey/bunch_boxes.hpp"

#include <cmath>
#include <vector>

#include <Eigen/LU>
#include <gtest/gtest.h>

#include "algorithms/pipelines/bunch_survey/close_viewpoint.hpp"
#include "tests/support/alloc_guard.hpp"

namespace pickline::pipelines {
namespace {

struct Stage {
    Arena arena = std::move(*Arena::create(4 << 20));
    BunchBoxes boxes;
    PointCloud cloud;
    std::vector<BunchBox> out = std::vector<BunchBox>(8);

    explicit Stage(BunchBoxParams p = {}) {
        p.maxFruits = 64;
        const Status s = boxes.configure(p, arena);
        EXPECT_TRUE(s.has_value()) << (s ? "" : s.error().message());
        cloud = *PointCloud::create(arena, 64, "test.centres");
    }
    void add(float x, float y, float z) { cloud.push(x, y, z, static_cast<std::uint32_t>(cloud.size())); }
    // A row of n touching fruits (35 mm apart) from (x, y, z) along `step`.
    void row(int n, Eigen::Vector3f start, Eigen::Vector3f step) {
        for (int i = 0; i < n; ++i) {
            const Eigen::Vector3f p = start + static_cast<float>(i) * step;
            add(p.x(), p.y(), p.z());
        }
    }
};

TEST(BunchBoxes, BunchesComeInPickingOrderWithTheirBoxes) {
    Stage s;
    s.row(4, {-300, 0, 1000}, {35, 0, 0});                 // 4 fruits, near
    s.row(6, {100, -50, 1100}, {0, 35, 0});                // 6 fruits: first
    s.row(4, {-300, 300, 900}, {35, 0, 0});                // 4 fruits, nearer: before the first four
    s.add(400, 400, 1000);                                 // alone: noise
    auto stats = s.boxes.process(s.cloud, s.out);
    ASSERT_TRUE(stats.has_value()) << stats.error().message();
    ASSERT_EQ(stats->bunches, 3u);
    EXPECT_EQ(stats->noise, 1u);
    EXPECT_EQ(s.out[0].fruitCount, 6u);
    EXPECT_EQ(s.out[0].order, 0);
    EXPECT_EQ(s.out[1].fruitCount, 4u);
    EXPECT_FLOAT_EQ(s.out[1].min_mm.z(), 900.0f);
    EXPECT_EQ(s.out[2].fruitCount, 4u);
    EXPECT_FLOAT_EQ(s.out[2].min_mm.z(), 1000.0f);
    EXPECT_EQ(s.out[2].order, 2);
    // Axis-aligned box of the six: x 100, y -50 .. 125, z 1100.
    EXPECT_FLOAT_EQ(s.out[0].min_mm.y(), -50.0f);
    EXPECT_FLOAT_EQ(s.out[0].max_mm.y(), 125.0f);
    EXPECT_FLOAT_EQ(s.out[0].min_mm.x(), 100.0f);
    EXPECT_FLOAT_EQ(s.out[0].max_mm.x(), 100.0f);
    // Its PCA box: the first axis along y, half extent 87.5 mm, centred on the row.
    EXPECT_NEAR(std::fabs(s.out[0].obbAxes.col(0).y()), 1.0f, 1e-5f);
    EXPECT_GT(s.out[0].obbAxes.col(0).y(), 0.0f);
    EXPECT_NEAR(s.out[0].obbHalfExtent_mm.x(), 87.5f, 1e-3f);
    EXPECT_NEAR(s.out[0].obbHalfExtent_mm.y(), 0.0f, 1e-3f);
    EXPECT_NEAR(s.out[0].obbCentre_mm.y(), 37.5f, 1e-3f);
    EXPECT_NEAR(s.out[0].obbAxes.determinant(), 1.0f, 1e-5f);
    EXPECT_EQ(s.boxes.labels()[14], clustering::kNoise);
}

TEST(BunchBoxes, ATiltedBunchHasATightOrientedBox) {
    Stage s;
    // Two rows of fruits along a diagonal in the x-z plane.
    const Eigen::Vector3f d = Eigen::Vector3f(1, 0, 1).normalized() * 30.0f;
    s.row(5, {0, 0, 1000}, d);
    s.row(5, {0, 30, 1000}, d);
    BunchBoxParams padded;
    padded.boxPadding_mm = 15.0f;
    Stage p(padded);
    p.row(5, {0, 0, 1000}, d);
    p.row(5, {0, 30, 1000}, d);
    ASSERT_EQ(s.boxes.process(s.cloud, s.out)->bunches, 1u);
    ASSERT_EQ(p.boxes.process(p.cloud, p.out)->bunches, 1u);
    const BunchBox& b = s.out[0];
    EXPECT_NEAR(std::fabs(b.obbAxes.col(0).dot(d.normalized())), 1.0f, 1e-5f);
    EXPECT_NEAR(b.obbHalfExtent_mm.x(), 60.0f, 1e-3f);
    EXPECT_NEAR(b.obbHalfExtent_mm.y(), 15.0f, 1e-3f);
    EXPECT_NEAR(b.obbHalfExtent_mm.z(), 0.0f, 1e-3f);
    // The axis-aligned box is larger: 120 / sqrt(2) ~ 84.9 mm along x and z.
    EXPECT_NEAR(b.max_mm.x() - b.min_mm.x(), 84.853f, 1e-2f);
    EXPECT_NEAR(p.out[0].obbHalfExtent_mm.z(), 15.0f, 1e-3f);
    EXPECT_NEAR(p.out[0].max_mm.x() - p.out[0].min_mm.x(), 84.853f + 30.0f, 1e-2f);
}

TEST(BunchBoxes, TwoBunchesTenMillimetresApartStaySeparate) {
    Stage s;
    // Fruits 35 mm across; two 3x3 bunches whose facing fruit surfaces are 10 mm apart (centres 45 mm).
    for (float i = 0.0f; i < 3.0f; i += 1.0f) {
        for (float j = 0.0f; j < 3.0f; j += 1.0f) {
            s.add(35.0f * i, 35.0f * j, 1000.0f);
            s.add(70.0f + 45.0f + 35.0f * i, 35.0f * j, 1000.0f);
        }
    }
    auto stats = s.boxes.process(s.cloud, s.out);
    ASSERT_TRUE(stats.has_value());
    EXPECT_EQ(stats->bunches, 2u);
    // 5 mm apart they join (centres 40 mm, within Eps 40 mm).
    Stage t;
    for (float i = 0.0f; i < 3.0f; i += 1.0f) {
        for (float j = 0.0f; j < 3.0f; j += 1.0f) {
            t.add(35.0f * i, 35.0f * j, 1000.0f);
            t.add(70.0f + 40.0f + 35.0f * i, 35.0f * j, 1000.0f);
        }
    }
    EXPECT_EQ(t.boxes.process(t.cloud, t.out)->bunches, 1u);
}

// Fruits as spheres (centre, radius) for the touching linkage; the cloud gets the sphere centres or,
// with surface points, the point of each sphere nearest the camera.
struct Fruits {
    std::vector<Eigen::Vector3f> centre;
    std::vector<float> radius;

    // A row along x from x0: each fruit `gap` mm from the previous one's surface.
    float row(float x0, float y, std::initializer_list<float> radii, float gap) {
        float x = x0;
        bool first = true;
        for (float r : radii) {
            if (!first) x += gap;
            x += r;
            centre.emplace_back(x, y, 1000.0f);
            radius.push_back(r);
            x += r;
            first = false;
        }
        return x;  // the last fruit's far surface
    }
    void into(PointCloud& cloud, bool surface) const {
        cloud.clear();
        for (std::size_t i = 0; i < centre.size(); ++i) {
            const Eigen::Vector3f p = surface ? Eigen::Vector3f(centre[i] * (1.0f - radius[i] / centre[i].norm()))
                                              : centre[i];
            cloud.push(p.x(), p.y(), p.z(), static_cast<std::uint32_t>(i));
        }
    }
};

BunchBoxParams touchingParams(bool surface) {
    BunchBoxParams p;
    p.linkage = BunchLinkage::kTouching;
    p.surfacePoints = surface;
    p.touchTolerance_mm = 3.0f;  // synthetic fruits touch exactly: a tolerance below the gaps tested
    return p;
}

TEST(BunchBoxes, TouchingLinkageKeepsBunchesOfMixedSizesApartDownToFiveMillimetres) {
    for (const bool surface : {false, true}) {
        for (const float gap : {5.0f, 10.0f, 15.0f}) {
            SCOPED_TRACE(testing::Message() << "gap " << gap << " mm, surface points " << surface);
            // Two rows of fruits 24-40 mm across, 1 mm apart within a bunch; the facing fruits are the
            // small ones (24 and 26 mm), whose centres are 35-45 mm apart across the gap.
            Fruits f;
            const float end = f.row(0.0f, 0.0f, {18.0f, 14.0f, 20.0f, 12.0f}, 1.0f);
            f.row(end + gap, 0.0f, {13.0f, 16.0f, 20.0f, 15.0f}, 1.0f);
            f.row(0.0f, 38.0f, {20.0f, 20.0f}, 1.0f);  // a second row on the first bunch's first fruit
            Stage s(touchingParams(surface));
            f.into(s.cloud, surface);
            auto stats = s.boxes.process(s.cloud, f.radius, s.out);
            ASSERT_TRUE(stats.has_value()) << stats.error().message();
            EXPECT_EQ(stats->bunches, 2u);
            EXPECT_EQ(stats->noise, 0u);
            const auto labels = s.boxes.labels();
            for (std::size_t i = 1; i < 4; ++i) EXPECT_EQ(labels[i], labels[0]);
            for (std::size_t i = 5; i < 8; ++i) EXPECT_EQ(labels[i], labels[4]);
            EXPECT_EQ(labels[8], labels[0]);
            EXPECT_EQ(labels[9], labels[0]);
            EXPECT_NE(labels[0], labels[4]);
            // The fixed Eps of 40 mm joins the sphere centres of the two small facing fruits.
            Stage fixed;
            f.into(fixed.cloud, false);
            EXPECT_EQ(fixed.boxes.process(fixed.cloud, fixed.out)->bunches, 1u);
        }
    }
}

TEST(BunchBoxes, TouchingLinkageKeepsOneBunchOfTouchingFruitsWhole) {
    // A winding chain of 12 fruits 24-40 mm across, each touching the previous one (0-2 mm apart).
    Fruits f;
    const float radii[] = {12, 20, 15, 18, 13, 20, 12, 16, 19, 14, 17, 12};
    const Eigen::Vector3f dirs[] = {{1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0, 0, 1}, {-1, 1, 1}, {1, 0, -1}};
    Eigen::Vector3f c(0, 0, 1000);
    for (int i = 0; i < 12; ++i) {
        if (i > 0) {
            const float gap = static_cast<float>(i % 3);  // 1, 2, 0 mm
            c += dirs[i % 6].normalized() * (radii[i - 1] + radii[i] + gap);
        }
        f.centre.push_back(c);
        f.radius.push_back(radii[i]);
    }
    for (const bool surface : {false, true}) {
        Stage s(touchingParams(surface));
        f.into(s.cloud, surface);
        auto stats = s.boxes.process(s.cloud, f.radius, s.out);
        ASSERT_TRUE(stats.has_value()) << stats.error().message();
        EXPECT_EQ(stats->bunches, 1u);
        EXPECT_EQ(s.out[0].fruitCount, 12u);
    }
    // A fruit 4 mm from the last one (and farther from the others) is no neighbour (tolerance 3 mm):
    // alone it is noise.
    f.centre.push_back(c + Eigen::Vector3f(1, 0, 0) * (12.0f + 12.0f + 4.0f));
    f.radius.push_back(12.0f);
    for (std::size_t i = 0; i + 1 < f.centre.size(); ++i) {
        ASSERT_GE((f.centre[i] - f.centre.back()).norm() - f.radius[i] - 12.0f, 3.9f) << i;
    }
    Stage s(touchingParams(false));
    f.into(s.cloud, false);
    auto stats = s.boxes.process(s.cloud, f.radius, s.out);
    ASSERT_TRUE(stats.has_value());
    EXPECT_EQ(stats->bunches, 1u);
    EXPECT_EQ(stats->noise, 1u);
    EXPECT_EQ(s.boxes.labels()[12], clustering::kNoise);
}

TEST(BunchBoxes, TouchingLinkageRejectsMissingOrBadRadiiAndHandlesDegenerateClouds) {
    Stage s(touchingParams(true));
    std::vector<float> radius(4, 15.0f);
    // Nothing in: no bunch, radii not needed.
    auto empty = s.boxes.process(s.cloud, {}, s.out);
    ASSERT_TRUE(empty.has_value());
    EXPECT_EQ(empty->bunches, 0u);
    s.add(0, 0, 1000);
    s.add(31, 0, 1000);
    s.add(62, 0, 1000);
    EXPECT_FALSE(s.boxes.process(s.cloud, std::span<const float>(radius).first(2), s.out).has_value());
    EXPECT_FALSE(s.boxes.process(s.cloud, s.out).has_value());
    radius[1] = std::nanf("");
    EXPECT_FALSE(s.boxes.process(s.cloud, radius, s.out).has_value());
    // Zero radii: points link within the tolerance only (none here); huge radii are clamped to
    // maxRadius_mm (30 mm: 31 mm apart is linked).
    std::fill(radius.begin(), radius.end(), 0.0f);
    auto none = s.boxes.process(s.cloud, radius, s.out);
    ASSERT_TRUE(none.has_value());
    EXPECT_EQ(none->bunches, 0u);
    EXPECT_EQ(none->noise, 3u);
    std::fill(radius.begin(), radius.end(), 1e6f);
    auto big = s.boxes.process(s.cloud, radius, s.out);
    ASSERT_TRUE(big.has_value());
    EXPECT_EQ(big->bunches, 1u);
    // All fruits at one point: one bunch.
    Stage same(touchingParams(false));
    for (int i = 0; i < 5; ++i) same.add(10, 20, 900);
    std::fill(radius.begin(), radius.end(), 15.0f);
    radius.push_back(15.0f);
    auto one = same.boxes.process(same.cloud, radius, same.out);
    ASSERT_TRUE(one.has_value());
    EXPECT_EQ(one->bunches, 1u);
    EXPECT_EQ(same.out[0].fruitCount, 5u);
    // Bad parameters.
    Arena arena = std::move(*Arena::create(1 << 20));
    BunchBoxes b;
    BunchBoxParams p = touchingParams(true);
    p.touchTolerance_mm = -1.0f;
    EXPECT_FALSE(b.configure(p, arena).has_value());
    p.touchTolerance_mm = 3.0f;
    p.maxRadius_mm = 0.0f;
    EXPECT_FALSE(b.configure(p, arena).has_value());
}

TEST(BunchBoxes, TouchingLinkageAllocatesNothing) {
    Fruits f;
    for (int k = 0; k < 8; ++k) {
        f.row(-800.0f + 200.0f * static_cast<float>(k), 0.0f, {12.0f, 20.0f, 15.0f, 18.0f}, 1.0f);
    }
    Stage s(touchingParams(true));
    f.into(s.cloud, true);
    ASSERT_EQ(s.boxes.process(s.cloud, f.radius, s.out)->bunches, 8u);
    test::AllocationGuard guard;
    for (int i = 0; i < 20; ++i) ASSERT_TRUE(s.boxes.process(s.cloud, f.radius, s.out).has_value());
    EXPECT_EQ(guard.total(), 0u);
}

TEST(BunchBoxes, FullOutputKeepsTheFirstToPickAndProcessAllocatesNothing) {
    Stage s;
    for (int k = 0; k < 10; ++k) s.row(3 + (k % 3), {-1000.0f + 200.0f * static_cast<float>(k), 0, 1000}, {35, 0, 0});
    std::vector<BunchBox> small(4);
    auto stats = s.boxes.process(s.cloud, small);
    ASSERT_TRUE(stats.has_value());
    EXPECT_EQ(stats->bunches, 4u);
    EXPECT_EQ(stats->overflow, 6u);
    // Three bunches of five (nearest first), then the nearest of the fours.
    EXPECT_EQ(small[0].fruitCount, 5u);
    EXPECT_EQ(small[1].fruitCount, 5u);
    EXPECT_EQ(small[2].fruitCount, 5u);
    EXPECT_EQ(small[3].fruitCount, 4u);
    EXPECT_LT(small[0].distance_mm, small[1].distance_mm);
    EXPECT_LT(small[1].distance_mm, small[2].distance_mm);
    EXPECT_FLOAT_EQ(small[0].centre_mm().x(), 70.0f);
    test::AllocationGuard guard;
    for (int i = 0; i < 20; ++i) ASSERT_TRUE(s.boxes.process(s.cloud, s.out).has_value());
    EXPECT_EQ(guard.total(), 0u);
}

TEST(CloseViewpoint, InFrontOfTheBoxLevelWithItsTopAndInsideTheWorkingRange) {
    BunchBox box;
    box.min_mm = {-40, -60, 950};
    box.max_mm = {40, 60, 1010};
    const ViewpointParams p;  // 100 mm; centre depth 100..400 mm
    RigidTransform robot;
    robot.rotation << 0, 0, 1, -1, 0, 0, 0, -1, 0;  // camera z forward -> robot x
    robot.translation_mm = {100, 0, 500};
    const CloseViewpoint v = closeViewpoint(box, p, robot);
    EXPECT_FLOAT_EQ(v.camera_mm.x(), 0.0f);
    EXPECT_FLOAT_EQ(v.camera_mm.y(), -60.0f);   // top surface (y down)
    EXPECT_FLOAT_EQ(v.camera_mm.z(), 850.0f);   // 100 mm before the front face
    EXPECT_FALSE(v.clamped);
    EXPECT_NEAR(v.robot_mm.x(), 950.0f, 1e-3f);
    EXPECT_NEAR(v.robot_mm.y(), 0.0f, 1e-3f);
    EXPECT_NEAR(v.robot_mm.z(), 560.0f, 1e-3f);
    // A deep box: the centre would be 100 + 300 mm away, beyond 400 mm... exactly at it: kept.
    box.max_mm.z() = 1550.0f;
    EXPECT_FALSE(closeViewpoint(box, p, RigidTransform::identity()).clamped);
    box.max_mm.z() = 1650.0f;  // centre 450 mm away: the camera comes closer
    const CloseViewpoint deep = closeViewpoint(box, p, RigidTransform::identity());
    EXPECT_TRUE(deep.clamped);
    EXPECT_FLOAT_EQ(deep.camera_mm.z(), 1300.0f - 400.0f);
    ViewpointParams near = p;
    near.standoff_mm = 20.0f;
    box.max_mm.z() = 1010.0f;
    const CloseViewpoint close = closeViewpoint(box, near, RigidTransform::identity());
    EXPECT_TRUE(close.clamped);
    EXPECT_FLOAT_EQ(close.camera_mm.z(), 980.0f - 100.0f);
    ViewpointParams bad;
    bad.maxCentreDepth_mm = 50.0f;
    EXPECT_FALSE(bad.validate().has_value());
}

}  // namespace
}  // namespace pickline::pipelines
