#include "algorithms/detection/box_centres.hpp"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "algorithms/registration/depth_registration.hpp"
#include "tests/algorithms/registration/twin_cameras.hpp"
#include "tests/support/alloc_guard.hpp"

namespace pickline::detection {
namespace {

namespace twin = registration::twin;

// Depth pixel (u, v) covers colour pixels 2u..2u+1 (twin_cameras.hpp): a box around depth pixels
// u0..u1 spans colour edges 2 u0 .. 2 u1 + 2.
Detection boxOverDepthPixels(int u0, int v0, int u1, int v1) {
    return Detection{2.0f * static_cast<float>(u0), 2.0f * static_cast<float>(v0), 2.0f * static_cast<float>(u1) + 2.0f,
                     2.0f * static_cast<float>(v1) + 2.0f, 0.9f, 0};
}

struct Stage {
    Arena arena;
    registration::DepthRegistration registration;
    registration::ColourGridRegistration grid;
    BoxCentres centres;
    PointCloud cloud;
    std::vector<float> radius = std::vector<float>(16);
    std::vector<std::uint16_t> depth = std::vector<std::uint16_t>(twin::kDw * twin::kDh, 1000);

    explicit Stage(BoxCentreParams params, int scale = 1) : arena(std::move(*Arena::create(4 << 20))) {
        registration::RegistrationParams rp;
        rp.gatherLabels = false;
        EXPECT_TRUE(registration.configure(rp, twin::depthCamera(), twin::colourCamera(), RigidTransform::identity(),
                                           arena).has_value());
        registration::ColourGridParams gp;
        gp.scale = scale;
        EXPECT_TRUE(grid.configure(gp, twin::depthCamera(), twin::colourCamera(), RigidTransform::identity(), arena)
                        .has_value());
        const Status s = centres.configure(params, twin::colourCamera(), arena);
        EXPECT_TRUE(s.has_value()) << (s ? "" : s.error().message());
        cloud = *PointCloud::create(arena, 16, "test.cloud");
    }
    void at(int u, int v, std::uint16_t z) { depth[static_cast<std::size_t>(v * twin::kDw + u)] = z; }
    Expected<BoxCentreStats> run(const std::vector<Detection>& detections) {
        auto r = registration.process(ConstDepthView::packed(depth.data(), twin::kDw, twin::kDh), ConstLabelView{});
        EXPECT_TRUE(r.has_value());
        auto g = grid.processDepth(registration.xyz(), registration.colourPixels(), registration.colourZ());
        EXPECT_TRUE(g.has_value());
        return centres.process(detections, grid, cloud, radius);
    }
};

TEST(BoxCentres, MedianIgnoresHolesAndOutliersAndBackProjectsTheBoxCentre) {
    BoxCentreParams p;
    p.windowFraction = 0.4f;
    Stage s(p);
    // A fruit face at 800 mm over depth pixels 14..26, with holes and one far outlier at its centre.
    for (int v = 14; v <= 26; ++v) {
        for (int u = 14; u <= 26; ++u) s.at(u, v, 800);
    }
    s.at(20, 20, 0);
    s.at(19, 20, 0);
    s.at(20, 19, 1190);
    s.at(21, 21, 790);
    const std::vector<Detection> dets = {boxOverDepthPixels(14, 14, 26, 26)};
    auto stats = s.run(dets);
    ASSERT_TRUE(stats.has_value()) << stats.error().message();
    EXPECT_EQ(stats->located, 1u);
    ASSERT_EQ(s.cloud.size(), 1u);
    // Centre edge coordinate 41 = pixel centre 40.5.
    const Eigen::Vector3d expect = twin::colourCamera().backproject(40.5, 40.5, 800.0);
    EXPECT_FLOAT_EQ(s.cloud.z()[0], 800.0f);
    EXPECT_NEAR(s.cloud.x()[0], expect.x(), 1e-3);
    EXPECT_NEAR(s.cloud.y()[0], expect.y(), 1e-3);
    EXPECT_EQ(s.cloud.pixel()[0], 0u);
    // Radius from the box: 26 colour px at fx 120 and 800 mm, halved.
    EXPECT_NEAR(s.radius[0], 0.5 * 26.0 / 120.0 * 800.0, 1e-3);
}

TEST(BoxCentres, TheWindowIsAFractionOfTheBox) {
    BoxCentreParams p;
    p.windowFraction = 0.2f;
    Stage s(p);
    // The box's centre pixels near, a ring of the box far: a small window reads only the centre.
    for (int v = 10; v <= 30; ++v) {
        for (int u = 10; u <= 30; ++u) s.at(u, v, (std::abs(u - 20) <= 2 && std::abs(v - 20) <= 2) ? 700 : 900);
    }
    const std::vector<Detection> dets = {boxOverDepthPixels(10, 10, 30, 30)};
    ASSERT_TRUE(s.run(dets).has_value());
    ASSERT_EQ(s.cloud.size(), 1u);
    EXPECT_FLOAT_EQ(s.cloud.z()[0], 700.0f);
    BoxCentreParams wide;
    wide.windowFraction = 1.0f;
    Stage w(wide);
    w.depth = s.depth;
    ASSERT_TRUE(w.run(dets).has_value());
    ASSERT_EQ(w.cloud.size(), 1u);
    EXPECT_FLOAT_EQ(w.cloud.z()[0], 900.0f);
}

TEST(BoxCentres, TooFewValidDepthsGiveNoCentreAndTheSphereModeMovesAlongTheRay) {
    BoxCentreParams p;
    p.minSamples = 3;
    Stage s(p, 2);
    for (int v = 0; v < twin::kDh; ++v) {
        for (int u = 30; u < twin::kDw; ++u) s.at(u, v, 0);  // right half: no depth
    }
    const std::vector<Detection> dets = {boxOverDepthPixels(40, 10, 50, 20), boxOverDepthPixels(5, 5, 15, 15)};
    auto stats = s.run(dets);
    ASSERT_TRUE(stats.has_value());
    EXPECT_EQ(stats->noDepth, 1u);
    EXPECT_EQ(stats->located, 1u);
    ASSERT_EQ(s.cloud.size(), 1u);
    EXPECT_EQ(s.cloud.pixel()[0], 1u);  // the second detection
    EXPECT_FLOAT_EQ(s.cloud.z()[0], 1000.0f);

    BoxCentreParams sphere;
    sphere.centre = CentreDepth::kSphereCentre;
    Stage c(sphere, 2);
    c.depth = s.depth;
    ASSERT_TRUE(c.run(dets).has_value());
    ASSERT_EQ(c.cloud.size(), 1u);
    const Eigen::Vector3d surface(s.cloud.x()[0], s.cloud.y()[0], s.cloud.z()[0]);
    const Eigen::Vector3d centre(c.cloud.x()[0], c.cloud.y()[0], c.cloud.z()[0]);
    EXPECT_NEAR((centre - surface).norm(), c.radius[0], 1e-2);
    EXPECT_NEAR(surface.normalized().dot(centre.normalized()), 1.0, 1e-9);
}

TEST(BoxCentres, MedianOfEvenCountIsTheMeanOfTheMiddleTwo) {
    float a[] = {4.0f, 1.0f, 3.0f, 2.0f};
    EXPECT_FLOAT_EQ(medianOf(a, 4), 2.5f);
    float b[] = {5.0f, 1.0f, 9.0f};
    EXPECT_FLOAT_EQ(medianOf(b, 3), 5.0f);
}

TEST(BoxCentres, BadParametersAreRefusedAndProcessAllocatesNothing) {
    Arena sizing = Arena::sizing();
    BoxCentres c;
    BoxCentreParams p;
    p.windowFraction = 0.0f;
    EXPECT_FALSE(c.configure(p, twin::colourCamera(), sizing).has_value());
    p = {};
    p.minSamples = 0;
    EXPECT_FALSE(c.configure(p, twin::colourCamera(), sizing).has_value());

    Stage s(BoxCentreParams{});
    const std::vector<Detection> dets = {boxOverDepthPixels(5, 5, 15, 15), boxOverDepthPixels(20, 20, 40, 40)};
    ASSERT_TRUE(s.run(dets).has_value());
    test::AllocationGuard guard;
    for (int i = 0; i < 20; ++i) ASSERT_TRUE(s.centres.process(dets, s.grid, s.cloud, s.radius).has_value());
    EXPECT_EQ(guard.total(), 0u);
}

}  // namespace
}  // namespace pickline::detection
