#include "algorithms/pipelines/bunch_survey/bunch_survey_pipeline.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/alloc_guard.hpp"

namespace pickline::pipelines {
namespace {

// A far-range RGB-D pair: depth 320x240 (fx 300), colour 640x480 (fx 600), colour 25 mm to the
// right of depth, both looking along z.
constexpr int kDw = 320, kDh = 240, kCw = 640, kCh = 480;

CameraModel depthCamera() {
    CameraModel m;
    m.intrinsics = {kDw, kDh, 300.0, 300.0, 159.5, 119.5, {0, 0, 0, 0, 0}};
    return m;
}
CameraModel colourCamera() {
    CameraModel m;
    m.intrinsics = {kCw, kCh, 600.0, 600.0, 319.5, 239.5, {0, 0, 0, 0, 0}};
    return m;
}
RigidTransform colourFromDepth() {
    RigidTransform t;
    t.translation_mm = {-25.0, 0.0, 0.0};
    return t;
}

constexpr double kRadius_mm = 17.5;  // litchi 35 mm across

struct Bunch {
    std::vector<Eigen::Vector3d> fruits;  // centres, colour camera frame
};

// A bunch of rows x columns fruits, 36 mm apart (nearly touching), in a plane facing the camera.
Bunch grid(Eigen::Vector3d topLeft, int rows, int columns, int skip = -1) {
    Bunch b;
    for (int r = 0; r < rows; ++r) {
        for (int c = 0; c < columns; ++c) {
            if (r * columns + c == skip) continue;
            b.fruits.push_back(topLeft + Eigen::Vector3d(36.0 * c, 36.0 * r, 6.0 * ((r + c) % 2)));
        }
    }
    return b;
}

struct Scene {
    std::vector<Bunch> bunches;
    std::vector<std::uint16_t> depth = std::vector<std::uint16_t>(kDw * kDh, 0);
    std::vector<detection::Detection> detections;
};

// Ray-casts the spheres from the depth camera (the nearest wins; a wall at 1300 mm behind), and
// gives each fruit the detector box of its sphere in the colour image.
Scene render(std::vector<Bunch> bunches) {
    Scene s;
    s.bunches = std::move(bunches);
    const RigidTransform depthFromColour = colourFromDepth().inverse();
    const CameraModel d = depthCamera();
    for (int v = 0; v < kDh; ++v) {
        for (int u = 0; u < kDw; ++u) {
            const Eigen::Vector3d ray = d.backproject(u, v, 1.0).normalized();
            double best = 1300.0 / ray.z();
            for (const Bunch& b : s.bunches) {
                for (const Eigen::Vector3d& cc : b.fruits) {
                    const Eigen::Vector3d c = depthFromColour.apply(cc);
                    const double bb = ray.dot(c);
                    const double disc = bb * bb - (c.squaredNorm() - kRadius_mm * kRadius_mm);
                    if (disc < 0.0) continue;
                    best = std::min(best, bb - std::sqrt(disc));
                }
            }
            s.depth[static_cast<std::size_t>(v * kDw + u)] = static_cast<std::uint16_t>(std::lround(best * ray.z()));
        }
    }
    const CameraModel col = colourCamera();
    for (const Bunch& b : s.bunches) {
        for (const Eigen::Vector3d& c : b.fruits) {
            Eigen::Vector2d px;
            EXPECT_TRUE(col.project(c, px));
            const double half = kRadius_mm * col.intrinsics.fx / c.z();
            // Edge coordinates: pixel centre + 0.5.
            const auto e = [](double v) { return static_cast<float>(v + 0.5); };
            s.detections.push_back({e(px.x() - half), e(px.y() - half), e(px.x() + half), e(px.y() + half), 0.9f, 0});
        }
    }
    return s;
}

// The point the survey reads for a fruit: its visible surface on the ray through its centre.
Eigen::Vector3d surfacePoint(const Eigen::Vector3d& c) { return c * ((c.norm() - kRadius_mm) / c.norm()); }

struct Survey {
    Arena arena;
    BunchSurveyPipeline pipeline;
};

std::unique_ptr<Survey> configured(const BunchSurveyParams& params) {
    Arena sizing = Arena::sizing();
    BunchSurveyPipeline probe;
    EXPECT_TRUE(probe.configure(params, depthCamera(), colourCamera(), colourFromDepth(), sizing).has_value());
    auto s = std::make_unique<Survey>(Survey{std::move(*Arena::create(sizing.used())), {}});
    const Status st = s->pipeline.configure(params, depthCamera(), colourCamera(), colourFromDepth(), s->arena);
    EXPECT_TRUE(st.has_value()) << (st ? "" : st.error().message());
    EXPECT_EQ(s->arena.used(), sizing.used());
    return s;
}

BunchSurveyParams surveyParams() {
    BunchSurveyParams p;
    p.registration.minDepth_mm = 550.0;
    p.registration.maxDepth_mm = 1400.0;  // the paper's far views: 0.8-1.4 m
    p.bunches.maxFruits = 64;
    p.bunches.maxBunches = 8;
    p.robotFromCamera.translation_mm = {0.0, 0.0, 200.0};
    return p;
}

// Three bunches: 8 fruits on the left; 6 and 5 on the right whose facing fruits are 10 mm apart
// (centres 45 mm), the five nearer than the six.
std::vector<Bunch> threeBunches() {
    return {grid({-280.0, -60.0, 1000.0}, 2, 4),
            grid({60.0, -40.0, 1050.0}, 2, 3),
            grid({60.0 + 72.0 + 45.0, -40.0, 1040.0}, 2, 3, 5)};
}

TEST(BunchSurveyPipeline, RecoversBunchesTheirOrderAndViewpoints) {
    const Scene scene = render(threeBunches());
    auto s = configured(surveyParams());
    auto report = s->pipeline.process(ConstDepthView::packed(scene.depth.data(), kDw, kDh), scene.detections);
    ASSERT_TRUE(report.has_value()) << report.error().message();
    EXPECT_EQ(report->detections, 19u);
    EXPECT_EQ(report->centres.located, 19u);
    EXPECT_EQ(report->bunches.noise, 0u);
    const auto bunches = s->pipeline.bunches();
    ASSERT_EQ(bunches.size(), 3u);
    // Most fruits first; then the six, which are fewer than eight but more than five.
    const int truthOf[3] = {0, 1, 2};
    for (int k = 0; k < 3; ++k) {
        const Bunch& truth = scene.bunches[static_cast<std::size_t>(truthOf[k])];
        const SurveyBunch& got = bunches[static_cast<std::size_t>(k)];
        EXPECT_EQ(got.box.order, k);
        ASSERT_EQ(got.box.fruitCount, truth.fruits.size()) << "bunch " << k;
        Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
        for (const Eigen::Vector3d& c : truth.fruits) {
            lo = lo.cwiseMin(surfacePoint(c));
            hi = hi.cwiseMax(surfacePoint(c));
        }
        // Depth is whole millimetres, read over depth pixels of 3.3 mm at 1 m.
        for (int a = 0; a < 3; ++a) {
            EXPECT_NEAR(got.box.min_mm(a), lo(a), 3.0) << "bunch " << k << " axis " << a;
            EXPECT_NEAR(got.box.max_mm(a), hi(a), 3.0) << "bunch " << k << " axis " << a;
        }
        const Eigen::Vector3d view(0.5 * (lo.x() + hi.x()), lo.y(), lo.z() - 100.0);
        EXPECT_NEAR((got.viewpoint.camera_mm.cast<double>() - view).norm(), 0.0, 4.0) << "bunch " << k;
        EXPECT_FALSE(got.viewpoint.clamped);
        EXPECT_NEAR((got.viewpoint.robot_mm - got.viewpoint.camera_mm).z(), 200.0f, 1e-3f);
    }
    // Every fruit of a bunch carries that bunch's id.
    const auto labels = s->pipeline.fruitBunch();
    ASSERT_EQ(labels.size(), 19u);
    std::size_t first = 0;
    for (int b = 0; b < 3; ++b) {
        const std::size_t n = scene.bunches[static_cast<std::size_t>(b)].fruits.size();
        for (std::size_t i = first; i < first + n; ++i) EXPECT_EQ(labels[i], labels[first]) << i;
        first += n;
    }
    EXPECT_NE(labels[0], labels[8]);
    EXPECT_NE(labels[8], labels[14]);
}

// Two 3x3 bunches brought together as in the paper's Sec. 3.2.2 experiment, side by side and along
// the 45 degree diagonal: `gap_mm` between the nearest fruit surfaces.
std::size_t bunchesAtGap(double gap_mm, bool diagonal) {
    const Eigen::Vector3d a(-120.0, -60.0, 1000.0);
    const Eigen::Vector3d corner = a + Eigen::Vector3d(72.0, diagonal ? 72.0 : 0.0, 0.0);
    const double centres = 2.0 * kRadius_mm + gap_mm;
    const Eigen::Vector3d b = corner + (diagonal ? Eigen::Vector3d(1.0, 1.0, 0.0).normalized() * centres
                                                 : Eigen::Vector3d(centres, 0.0, 0.0));
    const Scene scene = render({grid(a, 3, 3), grid(b, 3, 3)});
    auto s = configured(surveyParams());
    auto report = s->pipeline.process(ConstDepthView::packed(scene.depth.data(), kDw, kDh), scene.detections);
    EXPECT_TRUE(report.has_value());
    return s->pipeline.bunches().size();
}

TEST(BunchSurveyPipeline, BunchesTenMillimetresApartAreSeparated) {
    for (bool diagonal : {false, true}) {
        for (double gap : {10.0, 12.0, 15.0, 20.0, 40.0}) {
            EXPECT_EQ(bunchesAtGap(gap, diagonal), 2u) << (diagonal ? "diagonal" : "side by side") << ", gap " << gap;
        }
        EXPECT_EQ(bunchesAtGap(0.0, diagonal), 1u) << "touching bunches are one for DBSCAN";
        // The smallest gap from which the two stay apart, for the record (Eps 40 mm, 35 mm fruits).
        double from = -1.0;
        for (double gap = 10.0; gap >= 0.0; gap -= 1.0) {
            if (bunchesAtGap(gap, diagonal) != 2u) break;
            from = gap;
        }
        std::printf("bunch survey: two 3x3 bunches %s stay apart from a gap of %.0f mm (1 mm steps)\n",
                    diagonal ? "along the diagonal" : "side by side", from);
    }
}

TEST(BunchSurveyPipeline, DetectionsWithoutDepthAreCountedAndTheFrameGoesOn) {
    Scene scene = render(threeBunches());
    scene.detections.push_back({0.0f, 0.0f, 0.0f, 0.0f, 0.9f, 0});  // degenerate, at the corner
    std::fill(scene.depth.begin(), scene.depth.begin() + kDw * 20, std::uint16_t{0});  // a dark band
    scene.detections.push_back({100.0f, 5.0f, 120.0f, 25.0f, 0.9f, 0});
    auto s = configured(surveyParams());
    auto report = s->pipeline.process(ConstDepthView::packed(scene.depth.data(), kDw, kDh), scene.detections);
    ASSERT_TRUE(report.has_value());
    EXPECT_EQ(report->centres.noDepth, 2u);
    EXPECT_EQ(s->pipeline.bunches().size(), 3u);
    // A depth frame of the wrong size is an error, not a crash.
    std::vector<std::uint16_t> small(100 * 100, 1000);
    auto bad = s->pipeline.process(ConstDepthView::packed(small.data(), 100, 100), scene.detections);
    ASSERT_FALSE(bad.has_value());
    EXPECT_EQ(s->pipeline.bunches().size(), 0u);
}

TEST(BunchSurveyPipeline, MoreDetectionsThanCapacityAreReportedNotGrown) {
    const Scene scene = render(threeBunches());
    BunchSurveyParams p = surveyParams();
    p.bunches.maxFruits = 10;
    auto s = configured(p);
    auto report = s->pipeline.process(ConstDepthView::packed(scene.depth.data(), kDw, kDh), scene.detections);
    ASSERT_TRUE(report.has_value());
    EXPECT_EQ(report->centres.located, 10u);
    EXPECT_EQ(report->centres.overflow, 9u);
    EXPECT_TRUE(report->partial);
}

TEST(BunchSurveyPipeline, AllocatesNothingOver300FramesAfterWarmUp) {
    const Scene scene = render(threeBunches());
    auto s = configured(surveyParams());
    const ConstDepthView depth = ConstDepthView::packed(scene.depth.data(), kDw, kDh);
    ASSERT_TRUE(s->pipeline.process(depth, scene.detections).has_value());
    test::AllocationGuard guard;
    std::size_t bunches = 0;
    for (int f = 0; f < 300; ++f) {
        auto r = s->pipeline.process(depth, scene.detections);
        ASSERT_TRUE(r.has_value());
        bunches += s->pipeline.bunches().size();
    }
    EXPECT_EQ(guard.total(), 0u);
    EXPECT_EQ(bunches, 900u);
}

}  // namespace
}  // namespace pickline::pipelines
