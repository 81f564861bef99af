#include "algorithms/fitting/sphere_fit.hpp"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/alloc_guard.hpp"

namespace pickline::fitting {
namespace {

// Points on the part of a sphere facing the camera (-z), within `polarMax` of the view axis.
struct Cap {
    std::vector<float> x, y, z;
    std::vector<std::uint32_t> index;

    PointSubset subset() const { return {x.data(), y.data(), z.data(), index}; }
    void push(double px, double py, double pz) {
        index.push_back(static_cast<std::uint32_t>(x.size()));
        x.push_back(static_cast<float>(px));
        y.push_back(static_cast<float>(py));
        z.push_back(static_cast<float>(pz));
    }
};

Cap makeCap(const Eigen::Vector3d& c, double r, double polarMax, double noise_mm, std::uint64_t seed,
            int rings = 20) {
    Random rng(seed);
    Cap cap;
    for (int i = 0; i <= rings; ++i) {
        const double polar = polarMax * i / rings;
        const int around = 1 + static_cast<int>(40.0 * std::sin(polar));
        for (int j = 0; j < around; ++j) {
            const double az = 2.0 * M_PI * (j + 0.5 * rng.uniform()) / around;
            const double rr = r + noise_mm * rng.normalish();
            cap.push(c.x() + rr * std::sin(polar) * std::cos(az), c.y() + rr * std::sin(polar) * std::sin(az),
                     c.z() - rr * std::cos(polar));
        }
    }
    return cap;
}

TEST(SphereFit, ExactSphereGivesCentreAndRadius) {
    const Eigen::Vector3d c(40.0, -25.0, 820.0);
    const Cap cap = makeCap(c, 37.5, M_PI / 2.0, 0.0, 1);
    auto s = fitSphereLeastSquares(cap.subset());
    ASSERT_TRUE(s) << s.error().message();
    // float32 storage of the points (about 5e-5 mm at 820 mm) bounds the error.
    EXPECT_LT((s->centre_mm - c).norm(), 0.01);
    EXPECT_NEAR(s->radius_mm, 37.5, 0.01);
    EXPECT_NEAR(sphereInlierShare(cap.subset(), *s, 0.1), 1.0, 1e-12);
}

TEST(SphereFit, NoisyPartialCapsStayClose) {
    // A third of the sphere seen (polar 60 deg) with 1 mm noise: the D435i's noise near 0.8 m.
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
        const double k = static_cast<double>(seed);
        const Eigen::Vector3d c(-60.0 + 10.0 * k, 30.0, 700.0 + 40.0 * k);
        const Cap cap = makeCap(c, 35.0, M_PI / 3.0, 1.0, seed);
        auto s = fitSphereLeastSquares(cap.subset());
        ASSERT_TRUE(s);
        EXPECT_LT((s->centre_mm - c).norm(), 4.0) << "seed " << seed;
        EXPECT_NEAR(s->radius_mm, 35.0, 4.0) << "seed " << seed;
    }
}

TEST(SphereFit, MeanCentreLiesOnTheVisibleSide) {
    const Eigen::Vector3d c(0.0, 0.0, 800.0);
    const Cap cap = makeCap(c, 40.0, M_PI / 2.0, 0.0, 2, 60);
    const Eigen::Vector3d m = meanCentre(cap.subset());
    // The centroid of a hemisphere's surface is r/2 from the centre toward the camera.
    EXPECT_NEAR(m.x(), 0.0, 0.5);
    EXPECT_NEAR(m.y(), 0.0, 0.5);
    EXPECT_NEAR(m.z(), 780.0, 1.5);
}

TEST(SphereFit, DegenerateInputFails) {
    Cap plane;
    for (int i = 0; i < 10; ++i) {
        for (int j = 0; j < 10; ++j) plane.push(i, j, 800.0);
    }
    EXPECT_FALSE(fitSphereLeastSquares(plane.subset()));
    Cap three;
    three.push(0, 0, 800);
    three.push(1, 0, 800);
    three.push(0, 1, 801);
    EXPECT_FALSE(fitSphereLeastSquares(three.subset()));
}

TEST(RansacSphere, IgnoresOutliersThatPullTheLeastSquaresFit) {
    const Eigen::Vector3d c(20.0, 10.0, 900.0);
    Cap cap = makeCap(c, 32.0, M_PI / 2.5, 0.8, 3);
    // A leaf in front of the fruit: a patch of points 15-25 mm toward the camera.
    Random rng(11);
    const std::size_t fruitPoints = cap.index.size();
    for (std::size_t k = 0; k < fruitPoints / 3; ++k) {
        cap.push(c.x() + rng.uniform(-30.0, 0.0), c.y() + rng.uniform(-30.0, 30.0),
                 c.z() - 32.0 - rng.uniform(15.0, 25.0));
    }
    Arena arena = std::move(*Arena::create(1u << 20));
    RansacSphere ransac;
    ASSERT_TRUE(ransac.configure({.iterations = 300, .inlierThreshold_mm = 3.0, .maxPoints = 4096}, arena));
    Random random(5);
    auto r = ransac.fit(cap.subset(), random);
    ASSERT_TRUE(r) << r.error().message();
    EXPECT_LT((r->sphere.centre_mm - c).norm(), 2.0);
    EXPECT_NEAR(r->sphere.radius_mm, 32.0, 2.0);
    EXPECT_GE(r->inliers, fruitPoints * 9 / 10);
    auto lsq = fitSphereLeastSquares(cap.subset());
    ASSERT_TRUE(lsq);
    EXPECT_GT((lsq->centre_mm - c).norm(), (r->sphere.centre_mm - c).norm());
}

TEST(RansacSphere, SameSeedSameSphereAndNoAllocation) {
    const Cap cap = makeCap({0.0, 0.0, 700.0}, 40.0, M_PI / 3.0, 1.5, 4);
    Arena arena = std::move(*Arena::create(1u << 20));
    RansacSphere ransac;
    ASSERT_TRUE(ransac.configure({.maxPoints = 4096}, arena));
    Random a(42);
    Random b(42);
    auto first = ransac.fit(cap.subset(), a);
    test::AllocationGuard guard;
    auto second = ransac.fit(cap.subset(), b);
    EXPECT_EQ(guard.total(), 0u);
    ASSERT_TRUE(first && second);
    EXPECT_EQ(first->sphere.centre_mm, second->sphere.centre_mm);
    EXPECT_EQ(first->sphere.radius_mm, second->sphere.radius_mm);
}

TEST(RansacSphere, RadiusLimitsAndCapacity) {
    const Cap cap = makeCap({0.0, 0.0, 700.0}, 40.0, M_PI / 3.0, 0.0, 4);
    Arena arena = std::move(*Arena::create(1u << 20));
    RansacSphere small;
    ASSERT_TRUE(small.configure({.minRadius_mm = 5.0, .maxRadius_mm = 20.0, .maxPoints = 4096}, arena));
    Random random(1);
    EXPECT_FALSE(small.fit(cap.subset(), random));  // every candidate is about 40 mm
    RansacSphere tiny;
    ASSERT_TRUE(tiny.configure({.maxPoints = 16}, arena));
    EXPECT_FALSE(tiny.fit(cap.subset(), random));
    RansacSphere bad;
    EXPECT_FALSE(bad.configure({.minRadius_mm = 50.0, .maxRadius_mm = 20.0}, arena));
}

}  // namespace
}  // namespace pickline::fitting
