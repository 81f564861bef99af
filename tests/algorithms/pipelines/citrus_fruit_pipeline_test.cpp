#include "algorithms/pipelines/citrus_fruit/citrus_fruit_pipeline.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include "algorithms/core/labels.hpp"
#include "algorithms/core/random.hpp"
#include "algorithms/pipelines/citrus_fruit/sphere_fit.hpp"
#include "tests/support/alloc_guard.hpp"

namespace pickline::pipelines {
namespace {

constexpr int kW = 512;
constexpr int kH = 424;
constexpr double kF = 365.0;

CameraModel camera() {
    CameraModel m;
    m.intrinsics = {kW, kH, kF, kF, 256.0, 212.0, {0, 0, 0, 0, 0}};
    return m;
}

struct Ball {
    double x, y, z, r;
};

// Ray-casts spheres into a depth image (mm) and a label map of the same camera (the colour camera
// is the depth camera here: identity extrinsics).
struct Scene {
    std::vector<std::uint16_t> depth = std::vector<std::uint16_t>(kW * kH, 0);
    std::vector<std::uint8_t> labels = std::vector<std::uint8_t>(kW * kH, kLabelBackground);
    std::vector<Rgb8> colour = std::vector<Rgb8>(kW * kH, Rgb8{40, 90, 30});
};

Scene render(const std::vector<Ball>& balls) {
    Scene s;
    for (int v = 0; v < kH; ++v) {
        for (int u = 0; u < kW; ++u) {
            const double dx = (u - 256.0) / kF, dy = (v - 212.0) / kF, dz = 1.0;
            const double n = std::sqrt(dx * dx + dy * dy + dz * dz);
            double best = 1e9;
            for (const Ball& b : balls) {
                // |t d - c|^2 = r^2 with unit d
                const double ux = dx / n, uy = dy / n, uz = dz / n;
                const double bc = ux * b.x + uy * b.y + uz * b.z;
                const double disc = bc * bc - (b.x * b.x + b.y * b.y + b.z * b.z - b.r * b.r);
                if (disc < 0) continue;
                const double t = bc - std::sqrt(disc);
                if (t > 0 && t < best) best = t;
            }
            if (best < 1e9) {
                const std::size_t i = static_cast<std::size_t>(v * kW + u);
                s.depth[i] = static_cast<std::uint16_t>(std::lround(best * dz / n));
                s.labels[i] = kLabelFruit;
                s.colour[i] = Rgb8{static_cast<std::uint8_t>(200 + (u + v) % 40), 120, 20};
            } else {
                s.depth[static_cast<std::size_t>(v * kW + u)] = 2600;  // far canopy, filtered out
            }
        }
    }
    return s;
}

struct Fixture {
    Arena arena = std::move(*Arena::create(64u << 20));
    CitrusFruitPipeline pipeline;
    std::vector<FruitPose> fruits = std::vector<FruitPose>(32);

    Status configure(const CitrusFruitParams& params) {
        Arena sizing = Arena::sizing();
        PICKLINE_TRY(pipeline.configure(params, camera(), camera(), RigidTransform{}, sizing));
        return pipeline.configure(params, camera(), camera(), RigidTransform{}, arena);
    }
    Expected<CitrusFruitReport> run(const Scene& s) {
        return pipeline.process(ConstDepthView::packed(s.depth.data(), kW, kH),
                                ConstColourView::packed(s.colour.data(), kW, kH),
                                ConstLabelView::packed(s.labels.data(), kW, kH), fruits);
    }
};

const std::vector<Ball> kBalls = {{-120, -40, 600, 32}, {0, 30, 650, 28}, {150, -60, 700, 36}, {60, 120, 560, 30}};

const FruitPose* nearest(const std::vector<FruitPose>& fruits, std::uint32_t n, const Ball& b) {
    const FruitPose* best = nullptr;
    double bestD = 1e9;
    for (std::uint32_t i = 0; i < n; ++i) {
        const auto& c = fruits[i].centre_mm;
        const double d = std::hypot(double{c.x()} - b.x, double{c.y()} - b.y, double{c.z()} - b.z);
        if (d < bestD) {
            bestD = d;
            best = &fruits[i];
        }
    }
    return best;
}

TEST(CitrusFruitPipeline, SphereFitFindsEachFruitsCentreAndRadius) {
    Fixture f;
    ASSERT_TRUE(f.configure({}).has_value());
    const Scene s = render(kBalls);
    auto r = f.run(s);
    ASSERT_TRUE(r.has_value()) << r.error().message();
    EXPECT_EQ(r->fruits, kBalls.size());
    for (const Ball& b : kBalls) {
        const FruitPose* p = nearest(f.fruits, r->fruits, b);
        ASSERT_NE(p, nullptr);
        // Depth is rounded to 1 mm: the fit is good to about a millimetre.
        EXPECT_NEAR(p->centre_mm.x(), b.x, 1.5);
        EXPECT_NEAR(p->centre_mm.y(), b.y, 1.5);
        EXPECT_NEAR(p->centre_mm.z(), b.z, 2.0);
        EXPECT_NEAR(p->radius_mm, b.r, 1.5);
    }
}

TEST(CitrusFruitPipeline, PaperLocalisationIsTheMeanAndTheXExtent) {
    Fixture f;
    CitrusFruitParams params;
    params.localisation = CitrusLocalisation::kMeanExtent;
    params.pixelStride = 1;  // every pixel, as the paper: the x-extent reaches the silhouette
    ASSERT_TRUE(f.configure(params).has_value());
    auto r = f.run(render(kBalls));
    ASSERT_TRUE(r.has_value());
    ASSERT_EQ(r->fruits, kBalls.size());
    for (const Ball& b : kBalls) {
        const FruitPose* p = nearest(f.fruits, r->fruits, b);
        ASSERT_NE(p, nullptr);
        // The mean of the visible cap lies in front of the centre (about r/2 for a hemisphere).
        EXPECT_LT(p->centre_mm.z(), b.z - 0.3 * b.r);
        EXPECT_GT(p->centre_mm.z(), b.z - 0.7 * b.r);
        EXPECT_NEAR(p->radius_mm, b.r, 0.1 * b.r);
    }
}

// Two touching fruits side by side (centres one radius sum apart), as the generator's citrus
// groups have them.
const std::vector<Ball> kTouching = {{-31, 0, 620, 30}, {30, 4, 640, 29}};

TEST(CitrusFruitPipeline, TouchingNeighboursAreTwoFruitsWithTheCappedKernel) {
    CitrusFruitParams paper;  // the paper's clustering: d_c the 2 % quantile alone
    paper.clustering.dcMax_mm = 0.0;
    CitrusFruitParams capped;
    capped.clustering.dcMax_mm = 6.0;
    const Scene s = render(kTouching);
    Fixture f;
    ASSERT_TRUE(f.configure(paper).has_value());
    auto merged = f.run(s);
    ASSERT_TRUE(merged.has_value());
    Fixture g;
    ASSERT_TRUE(g.configure(capped).has_value());
    auto r = g.run(s);
    ASSERT_TRUE(r.has_value());
    EXPECT_LT(r->clustering.dc_mm, merged->clustering.dc_mm);
    EXPECT_EQ(r->duplicates, 0u);
    ASSERT_EQ(r->fruits, 2u) << "paper's d_c " << merged->clustering.dc_mm << " mm: " << merged->fruits << " fruits";
    for (const Ball& b : kTouching) {
        const FruitPose* p = nearest(g.fruits, r->fruits, b);
        ASSERT_NE(p, nullptr);
        EXPECT_NEAR(p->centre_mm.x(), b.x, 3.0);
        EXPECT_NEAR(p->centre_mm.y(), b.y, 3.0);
        EXPECT_NEAR(p->centre_mm.z(), b.z, 3.0);
        EXPECT_NEAR(p->radius_mm, b.r, 3.0);
    }
}

TEST(CitrusFruitPipeline, PiecesOfOneFruitAreReportedOnce) {
    // A leaf-wide band of background across a fruit (14 rows, 23 mm at 600 mm: more than
    // delta_min) cuts its candidates in an upper and a lower cluster.
    const Ball ball{0, 0, 600, 38};
    Scene s = render({ball});
    for (int v = 205; v < 219; ++v) {
        for (int u = 0; u < kW; ++u) {
            s.labels[static_cast<std::size_t>(v * kW + u)] = kLabelBackground;
            s.depth[static_cast<std::size_t>(v * kW + u)] = 2600;
        }
    }
    CitrusFruitParams keepAll;
    keepAll.duplicateShare = 0.0;
    Fixture f;
    ASSERT_TRUE(f.configure(keepAll).has_value());
    auto both = f.run(s);
    ASSERT_TRUE(both.has_value());
    ASSERT_EQ(both->fruits, 2u);
    Fixture g;
    ASSERT_TRUE(g.configure({}).has_value());
    auto once = g.run(s);
    ASSERT_TRUE(once.has_value());
    EXPECT_EQ(once->duplicates, 1u);
    ASSERT_EQ(once->fruits, 1u);
    EXPECT_NEAR(g.fruits[0].centre_mm.z(), ball.z, 4.0);
    CitrusFruitParams bad;
    bad.duplicateShare = -1.0;
    Fixture h;
    EXPECT_FALSE(h.configure(bad).has_value());
}

TEST(CitrusFruitPipeline, SteadyStateDoesNotAllocate) {
    Fixture f;
    ASSERT_TRUE(f.configure({}).has_value());
    const Scene s = render(kBalls);
    ASSERT_TRUE(f.run(s).has_value());
    test::AllocationGuard guard;
#if PICKLINE_UNDER_EMULATOR
    constexpr int kFrames = 10;
#else
    constexpr int kFrames = 100;
#endif
    for (int i = 0; i < kFrames; ++i) ASSERT_TRUE(f.run(s).has_value());
    EXPECT_EQ(guard.total(), 0u);
}

TEST(CitrusFruitPipeline, EmptyAndWrongFrames) {
    Fixture f;
    ASSERT_TRUE(f.configure({}).has_value());
    auto r = f.run(render({}));
    ASSERT_TRUE(r.has_value());
    EXPECT_EQ(r->fruits, 0u);
    std::vector<std::uint16_t> small(100 * 100, 600);
    const Scene s0 = render({});
    std::vector<std::uint8_t> labels(kW * kH, kLabelFruit);
    EXPECT_FALSE(f.pipeline
                     .process(ConstDepthView::packed(small.data(), 100, 100),
                              ConstColourView::packed(s0.colour.data(), kW, kH),
                              ConstLabelView::packed(labels.data(), kW, kH), f.fruits)
                     .has_value());
    CitrusFruitParams bad;
    bad.pixelStride = 0;
    Fixture g;
    EXPECT_FALSE(g.configure(bad).has_value());
}

TEST(SphereFit, IgnoresOutliersOffTheSurface) {
    Random rng(5);
    std::vector<float> x, y, z;
    for (int k = 0; k < 400; ++k) {
        double dx, dy, dz, n2;
        do {
            dx = rng.uniform(-1, 1);
            dy = rng.uniform(-1, 1);
            dz = rng.uniform(-1, 0);
            n2 = dx * dx + dy * dy + dz * dz;
        } while (n2 > 1 || n2 < 0.01);
        const double n = std::sqrt(n2);
        const double r = 30.0 + 0.3 * rng.normalish();
        x.push_back(static_cast<float>(10 + r * dx / n));
        y.push_back(static_cast<float>(-20 + r * dy / n));
        z.push_back(static_cast<float>(700 + r * dz / n));
    }
    for (int k = 0; k < 30; ++k) {  // flying pixels behind the fruit
        x.push_back(static_cast<float>(rng.uniform(-20, 40)));
        y.push_back(static_cast<float>(rng.uniform(-50, 10)));
        z.push_back(static_cast<float>(rng.uniform(720, 900)));
    }
    std::vector<std::uint32_t> idx(x.size());
    for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = static_cast<std::uint32_t>(i);
    std::vector<double> scratch(idx.size());
    std::vector<std::uint8_t> keep(idx.size());
    Sphere s;
    ASSERT_TRUE(fitSphere(x.data(), y.data(), z.data(), idx, {}, scratch, keep, s));
    EXPECT_NEAR(s.centre[0], 10.0, 0.5);
    EXPECT_NEAR(s.centre[1], -20.0, 0.5);
    EXPECT_NEAR(s.centre[2], 700.0, 0.7);
    EXPECT_NEAR(s.radius, 30.0, 0.5);
    EXPECT_LE(s.inliers, 405u);
    EXPECT_FALSE(fitSphere(x.data(), y.data(), z.data(), std::span<const std::uint32_t>(idx.data(), 3), {}, scratch,
                           keep, s));
}

}  // namespace
}  // namespace pickline::pipelines
