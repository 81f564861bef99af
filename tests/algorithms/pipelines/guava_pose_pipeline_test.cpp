#include "algorithms/pipelines/guava_pose/guava_pose_pipeline.hpp"

#include <cmath>
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include "algorithms/core/labels.hpp"
#include "tests/support/alloc_guard.hpp"

namespace pickline::pipelines {
namespace {

constexpr int kW = 512;
constexpr int kH = 424;
constexpr double kF = 365.0;
constexpr double kCx = 256.0;
constexpr double kCy = 212.0;

CameraModel camera() {
    CameraModel m;
    m.intrinsics = {kW, kH, kF, kF, kCx, kCy, {0, 0, 0, 0, 0}};
    return m;
}

struct Branch {
    Eigen::Vector3d a, b;  // axis end points, mm
    double radius_mm;
};
struct Fruit {
    Eigen::Vector3d centre;
    double radius_mm;
};

struct Scene {
    std::vector<std::uint16_t> depth = std::vector<std::uint16_t>(kW * kH, 0);
    std::vector<std::uint8_t> labels = std::vector<std::uint8_t>(kW * kH, kLabelBackground);
};

// Ray-casts cylinders (branches) and spheres (fruits) per pixel; the nearest surface wins.
Scene render(const std::vector<Branch>& branches, const std::vector<Fruit>& fruits) {
    Scene s;
    for (int v = 0; v < kH; ++v) {
        for (int u = 0; u < kW; ++u) {
            const Eigen::Vector3d ray = Eigen::Vector3d((u - kCx) / kF, (v - kCy) / kF, 1.0).normalized();
            double best = 1e9;
            std::uint8_t label = kLabelBackground;
            for (const Fruit& f : fruits) {
                const double b = ray.dot(f.centre);
                const double disc = b * b - (f.centre.squaredNorm() - f.radius_mm * f.radius_mm);
                if (disc < 0.0) continue;
                const double t = b - std::sqrt(disc);
                if (t > 0.0 && t < best) {
                    best = t;
                    label = kLabelFruit;
                }
            }
            for (const Branch& br : branches) {
                // Closest approach of the ray to the axis segment, then a cylinder test there.
                const Eigen::Vector3d d = (br.b - br.a).normalized();
                const double len = (br.b - br.a).norm();
                const Eigen::Vector3d w0 = -br.a;
                const double a = 1.0, bb = ray.dot(d), c = 1.0, dd = ray.dot(w0), e = d.dot(w0);
                const double den = a * c - bb * bb;
                if (den < 1e-12) continue;
                const double t = (bb * e - c * dd) / den;
                double sAxis = (a * e - bb * dd) / den;
                if (sAxis < 0.0 || sAxis > len || t <= 0.0) continue;
                const double gap = (ray * t - (br.a + d * sAxis)).norm();
                if (gap > br.radius_mm) continue;
                const double tSurface = t - std::sqrt(br.radius_mm * br.radius_mm - gap * gap);
                if (tSurface < best) {
                    best = tSurface;
                    label = kLabelTwig;
                }
            }
            if (label == kLabelBackground) continue;
            const double z = best * ray.z();
            s.depth[static_cast<std::size_t>(v * kW + u)] = static_cast<std::uint16_t>(std::lround(z));
            s.labels[static_cast<std::size_t>(v * kW + u)] = label;
        }
    }
    return s;
}

// Two mother branches, each with fruits hanging below; a fruit far from any branch.
struct Truth {
    std::vector<Branch> branches = {
        {{-260.0, -160.0, 820.0}, {20.0, -130.0, 860.0}, 6.0},
        {{40.0, -60.0, 900.0}, {300.0, -90.0, 880.0}, 5.0},
    };
    std::vector<Fruit> fruits = {
        {{-190.0, -100.0, 835.0}, 35.0},
        {{-70.0, -80.0, 845.0}, 32.0},
        {{120.0, 5.0, 895.0}, 40.0},
        {{240.0, 0.0, 885.0}, 36.0},
        {{-150.0, 200.0, 800.0}, 30.0},  // no branch near it
    };
};

Eigen::Vector3d truePose(const Truth& t, const Fruit& f, int* branch) {
    double best = 1e9;
    Eigen::Vector3d pose = Eigen::Vector3d::Zero();
    for (int k = 0; k < static_cast<int>(t.branches.size()); ++k) {
        const Branch& b = t.branches[static_cast<std::size_t>(k)];
        const Eigen::Vector3d d = (b.b - b.a).normalized();
        const double s = std::clamp((f.centre - b.a).dot(d), 0.0, (b.b - b.a).norm());
        const Eigen::Vector3d n = b.a + d * s;
        if ((f.centre - n).norm() < best) {
            best = (f.centre - n).norm();
            pose = (f.centre - n).normalized();
            *branch = k;
        }
    }
    return pose;
}

double angleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180.0 / M_PI;
}

struct Fixture {
    Arena arena = std::move(*Arena::create(64u << 20));
    GuavaPosePipeline pipeline;
    GuavaPoseParams params;
    std::vector<FruitPose> fruits = std::vector<FruitPose>(16);
    Status configure() {
        params.registration.minDepth_mm = 500.0;
        params.registration.maxDepth_mm = 1200.0;
        params.maxBranchDistance_mm = 120.0;
        return pipeline.configure(params, camera(), camera(), RigidTransform::identity(), arena);
    }
    Expected<GuavaPoseReport> run(const Scene& s) {
        return pipeline.process(ConstDepthView::packed(s.depth.data(), kW, kH),
                                ConstLabelView::packed(s.labels.data(), kW, kH), fruits);
    }
};

const FruitPose* matchOf(const std::vector<FruitPose>& found, std::uint32_t n, const Fruit& f) {
    for (std::uint32_t k = 0; k < n; ++k) {
        if ((found[k].centre_mm.cast<double>() - f.centre).norm() < f.radius_mm) return &found[k];
    }
    return nullptr;
}

void expectScene(Fixture& fx, const Truth& t, FruitCentreMethod method) {
    fx.params.centre = method;
    ASSERT_TRUE(fx.configure());
    const Scene s = render(t.branches, t.fruits);
    auto r = fx.run(s);
    ASSERT_TRUE(r) << r.error().message();
    EXPECT_EQ(r->fruits, t.fruits.size());
    EXPECT_GE(r->segments.segments, 2u);
    for (std::size_t i = 0; i < t.fruits.size(); ++i) {
        const Fruit& f = t.fruits[i];
        const FruitPose* p = matchOf(fx.fruits, r->fruits, f);
        ASSERT_NE(p, nullptr) << "fruit " << i;
        if (method != FruitCentreMethod::kBoundingBox) {
            EXPECT_LT((p->centre_mm.cast<double>() - f.centre).norm(), 3.0) << "fruit " << i;
            EXPECT_NEAR(p->radius_mm, f.radius_mm, 3.0) << "fruit " << i;
            EXPECT_GT(p->confidence, 0.9f);
        }
        if (i == 4) {
            EXPECT_EQ(p->branchId, -1);
            EXPECT_NE(p->flags & kFruitPoseNoBranch, 0);
            // The viewing ray reversed.
            EXPECT_LT(angleDeg(p->approach.cast<double>(), -p->centre_mm.cast<double>()), 1e-3);
            continue;
        }
        int branch = -1;
        const Eigen::Vector3d q = truePose(t, f, &branch);
        ASSERT_GE(p->branchId, 0) << "fruit " << i;
        EXPECT_NEAR(p->approach.norm(), 1.0f, 1e-5f);
        const double limit = method == FruitCentreMethod::kBoundingBox ? 25.0 : 8.0;
        EXPECT_LT(angleDeg(p->approach.cast<double>(), q), limit) << "fruit " << i;
    }
}

TEST(GuavaPosePipeline, SphereFitCentresAndPoses) {
    Fixture f;
    expectScene(f, Truth{}, FruitCentreMethod::kSphereFit);
}

TEST(GuavaPosePipeline, RansacSphereCentresAndPoses) {
    Fixture f;
    expectScene(f, Truth{}, FruitCentreMethod::kRansacSphere);
}

TEST(GuavaPosePipeline, BoundingBoxCentresAndPoses) {
    Fixture f;
    expectScene(f, Truth{}, FruitCentreMethod::kBoundingBox);
}

// A thin twig in front of a fruit cuts its visible surface in two clusters: merged, they are one
// fruit with the true centre; without merging, two.
TEST(GuavaPosePipeline, FragmentsOfOneFruitAreMerged) {
    const std::vector<Fruit> fruit = {{{0.0, 0.0, 800.0}, 38.0}};
    const std::vector<Branch> twig = {{{-120.0, -5.0, 730.0}, {120.0, 5.0, 730.0}, 3.0}};
    const Scene s = render(twig, fruit);
    for (double fraction : {0.6, 0.0}) {
        Fixture f;
        f.params.mergeFraction = fraction;
        f.params.mergeOnSphere = fraction > 0.0 ? 0.8 : 0.0;
        ASSERT_TRUE(f.configure());
        auto r = f.run(s);
        ASSERT_TRUE(r) << r.error().message();
        EXPECT_GE(r->clustering.clusterCount, 2u);
        if (fraction > 0.0) {
            ASSERT_EQ(r->fruits, 1u);
            EXPECT_EQ(r->merged, r->clustering.clusterCount - 1u);
            EXPECT_LT((f.fruits[0].centre_mm.cast<double>() - fruit[0].centre).norm(), 2.0);
            EXPECT_NEAR(f.fruits[0].radius_mm, 38.0, 2.0);
        } else {
            EXPECT_EQ(r->fruits, r->clustering.clusterCount);
            EXPECT_EQ(r->merged, 0u);
        }
    }
}

// Fruit-labelled pixels on a flat leaf behind are no sphere: not reported with a sphere method.
TEST(GuavaPosePipeline, ClustersOffTheSphereAreRejected) {
    Scene s = render({}, {{{0.0, 0.0, 800.0}, 35.0}});
    for (int v = 300; v < 340; ++v) {
        for (int u = 100; u < 160; ++u) {
            s.depth[static_cast<std::size_t>(v * kW + u)] = static_cast<std::uint16_t>(900 + (u - 100));
            s.labels[static_cast<std::size_t>(v * kW + u)] = kLabelFruit;
        }
    }
    Fixture f;
    ASSERT_TRUE(f.configure());
    auto r = f.run(s);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->fruits, 1u);
    EXPECT_EQ(r->rejected, 1u);
    Fixture box;
    box.params.centre = FruitCentreMethod::kBoundingBox;
    ASSERT_TRUE(box.configure());
    auto all = box.run(s);
    ASSERT_TRUE(all);
    EXPECT_EQ(all->fruits, 2u);
}

// A fruit hanging 70 mm below its branch with another branch passing 55 mm below it: the nearest
// segment (the paper's rule) is the lower one; with motherBranchAbove, the one above.
TEST(GuavaPosePipeline, MotherBranchAboveTheFruit) {
    const std::vector<Branch> branches = {{{-200.0, -70.0, 850.0}, {200.0, -70.0, 850.0}, 6.0},
                                          {{-200.0, 55.0, 830.0}, {200.0, 55.0, 830.0}, 6.0}};
    const std::vector<Fruit> fruit = {{{0.0, 0.0, 850.0}, 30.0}};
    const Scene s = render(branches, fruit);
    for (bool above : {false, true}) {
        Fixture f;
        f.params.motherBranchAbove = above;
        ASSERT_TRUE(f.configure());
        auto r = f.run(s);
        ASSERT_TRUE(r) << r.error().message();
        ASSERT_EQ(r->fruits, 1u);
        ASSERT_GE(f.fruits[0].branchId, 0);
        // Up is -y: from a branch above, the approach points down (+y).
        if (above) {
            EXPECT_GT(f.fruits[0].approach.y(), 0.9f);
        } else {
            EXPECT_LT(f.fruits[0].approach.y(), -0.9f);
        }
    }
}

TEST(GuavaPosePipeline, SameFrameSameTargets) {
    Fixture a;
    Fixture b;
    ASSERT_TRUE(a.configure());
    ASSERT_TRUE(b.configure());
    const Truth t;
    const Scene s = render(t.branches, t.fruits);
    const Scene empty = render({}, {});
    ASSERT_TRUE(a.run(empty));  // a frame before does not change the next one
    auto ra = a.run(s);
    auto rb = b.run(s);
    ASSERT_TRUE(ra && rb);
    ASSERT_EQ(ra->fruits, rb->fruits);
    for (std::uint32_t k = 0; k < ra->fruits; ++k) {
        EXPECT_EQ(a.fruits[k].centre_mm, b.fruits[k].centre_mm);
        EXPECT_EQ(a.fruits[k].approach, b.fruits[k].approach);
        EXPECT_EQ(a.fruits[k].branchId, b.fruits[k].branchId);
    }
}

TEST(GuavaPosePipeline, EmptyAndBadFrames) {
    Fixture f;
    ASSERT_TRUE(f.configure());
    const Scene empty = render({}, {});
    auto r = f.run(empty);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->fruits, 0u);
    std::vector<std::uint16_t> wrong(100 * 100, 800);
    std::vector<std::uint8_t> labels(100 * 100, kLabelFruit);
    EXPECT_FALSE(f.pipeline.process(ConstDepthView::packed(wrong.data(), 100, 100),
                                    ConstLabelView::packed(labels.data(), 100, 100), f.fruits));
}

TEST(GuavaPosePipeline, FullOutputsAreCountedAsPartial) {
    Fixture f;
    ASSERT_TRUE(f.configure());
    const Truth t;
    const Scene s = render(t.branches, t.fruits);
    std::vector<FruitPose> two(2);
    auto r = f.pipeline.process(ConstDepthView::packed(s.depth.data(), kW, kH),
                                ConstLabelView::packed(s.labels.data(), kW, kH), two);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->fruits, 2u);
    EXPECT_EQ(r->overflow, 3u);
    EXPECT_TRUE(r->partial);
}

TEST(GuavaPosePipeline, ConfigureOnSizingArenaThenReal) {
    GuavaPoseParams params;
    Arena sizing = Arena::sizing();
    GuavaPosePipeline p;
    ASSERT_TRUE(p.configure(params, camera(), camera(), RigidTransform::identity(), sizing));
    auto real = Arena::create(sizing.used());
    ASSERT_TRUE(real);
    GuavaPosePipeline q;
    EXPECT_TRUE(q.configure(params, camera(), camera(), RigidTransform::identity(), *real));
    params.maxRadius_mm = 1.0;
    EXPECT_FALSE(q.configure(params, camera(), camera(), RigidTransform::identity(), *real));
}

// Zero heap allocations per frame after warm-up, over 300 frames (rules of the house 1).
TEST(GuavaPosePipeline, NoAllocationOver300Frames) {
    for (FruitCentreMethod method : {FruitCentreMethod::kSphereFit, FruitCentreMethod::kRansacSphere}) {
        Fixture f;
        f.params.centre = method;
        f.params.segments.iterations = 500;  // the guard counts, it does not time
        ASSERT_TRUE(f.configure());
        const Truth t;
        const Scene scenes[2] = {render(t.branches, t.fruits), render({}, {})};
        ASSERT_TRUE(f.run(scenes[0]));
        test::AllocationGuard guard;
        std::uint32_t found = 0;
        for (int frame = 0; frame < 300; ++frame) {
            auto r = f.run(scenes[frame % 7 == 3 ? 1 : 0]);
            ASSERT_TRUE(r);
            found += r->fruits;
        }
        EXPECT_EQ(guard.total(), 0u);
        EXPECT_GT(found, 0u);
    }
}

}  // namespace
}  // namespace pickline::pipelines
