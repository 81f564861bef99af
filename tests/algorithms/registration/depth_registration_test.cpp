#include "algorithms/registration/depth_registration.hpp"

#include <array>
#include <cmath>
#include <cstring>
#include <vector>

#include <gtest/gtest.h>

#include "algorithms/core/labels.hpp"
#include "algorithms/core/random.hpp"
#include "tests/support/alloc_guard.hpp"

namespace pickline::registration {
namespace {

CameraModel camera(int w, int h, double f, std::array<double, 5> distortion = {}) {
    CameraModel m;
    m.intrinsics = {w, h, f, f, (w - 1) / 2.0, (h - 1) / 2.0, distortion};
    return m;
}

// A label map whose value encodes the pixel, so a test can read back where a depth pixel looked.
std::vector<std::uint8_t> codedLabels(int w, int h) {
    std::vector<std::uint8_t> l(static_cast<std::size_t>(w * h));
    for (int v = 0; v < h; ++v) {
        for (int u = 0; u < w; ++u) l[static_cast<std::size_t>(v * w + u)] = static_cast<std::uint8_t>(1 + (u * 7 + v * 13) % 250);
    }
    return l;
}

struct Rig {
    Arena arena = std::move(*Arena::create(12u << 20));
    DepthRegistration reg;
    CameraModel depth, colour;
    std::vector<std::uint16_t> depthPixels;
    std::vector<std::uint8_t> labels;
    Rig(const CameraModel& d, const CameraModel& c, const RigidTransform& t,
        RegistrationParams params = {})
        : depth(d), colour(c),
          depthPixels(static_cast<std::size_t>(d.intrinsics.width * d.intrinsics.height)),
          labels(codedLabels(c.intrinsics.width, c.intrinsics.height)) {
        EXPECT_TRUE(reg.configure(params, d, c, t, arena));
    }
    Expected<RegistrationStats> run() {
        return reg.process(ConstDepthView::packed(depthPixels.data(), depth.intrinsics.width, depth.intrinsics.height),
                           ConstLabelView::packed(labels.data(), colour.intrinsics.width, colour.intrinsics.height));
    }
    std::uint8_t colourLabel(int u, int v) const {
        return labels[static_cast<std::size_t>(v * colour.intrinsics.width + u)];
    }
    void fill(std::uint16_t d) { std::fill(depthPixels.begin(), depthPixels.end(), d); }
};

TEST(DepthRegistration, IdentityPairCopiesTheLabelMapAndBackProjects) {
    const CameraModel cam = camera(64, 48, 60.0);
    Rig rig(cam, cam, RigidTransform::identity());
    rig.fill(800);
    auto s = rig.run();
    ASSERT_TRUE(s);
    EXPECT_EQ(s->valid, 64u * 48u);
    const auto aligned = rig.reg.alignedLabels();
    const auto xyz = rig.reg.xyz();
    for (int v = 0; v < 48; ++v) {
        for (int u = 0; u < 64; ++u) {
            ASSERT_EQ(aligned.at(u, v), rig.colourLabel(u, v));
            EXPECT_FLOAT_EQ(xyz.z_mm.at(u, v), 800.0f);
            EXPECT_NEAR(xyz.x_mm.at(u, v), 800.0 * (u - 31.5) / 60.0, 1e-3);
            EXPECT_NEAR(xyz.y_mm.at(u, v), 800.0 * (v - 23.5) / 60.0, 1e-3);
        }
    }
}

// Without the label gather: the same XYZ planes and projections, and no labels.
TEST(DepthRegistration, WithoutTheGatherKeepsXyzAndProjections) {
    const CameraModel cam = camera(64, 48, 60.0);
    Rig full(cam, cam, RigidTransform::identity());
    RegistrationParams p;
    p.gatherLabels = false;
    Rig bare(cam, cam, RigidTransform::identity(), p);
    for (Rig* r : {&full, &bare}) {
        for (std::size_t i = 0; i < r->depthPixels.size(); ++i) r->depthPixels[i] = static_cast<std::uint16_t>(i % 7 == 0 ? 0 : 600 + i % 500);
        ASSERT_TRUE(r->run());
    }
    for (int v = 0; v < 48; ++v) {
        for (int u = 0; u < 64; ++u) {
            EXPECT_EQ(bare.reg.alignedLabels().at(u, v), kLabelBackground);
            EXPECT_EQ(bare.reg.xyz().z_mm.at(u, v), full.reg.xyz().z_mm.at(u, v));
            EXPECT_EQ(bare.reg.xyz().x_mm.at(u, v), full.reg.xyz().x_mm.at(u, v));
        }
    }
    const std::size_t n = 64 * 48;
    for (std::size_t i = 0; i < n; ++i) {
        ASSERT_EQ(bare.reg.colourPixels()[i], full.reg.colourPixels()[i]);
        if (full.reg.colourPixels()[i] != DepthRegistration::kNoColourPixel) {
            ASSERT_EQ(bare.reg.colourZ()[i], full.reg.colourZ()[i]);
            // Identity pair: depth pixel (u, v) projects to colour pixel (u, v).
            ASSERT_EQ(full.reg.colourPixels()[i], static_cast<std::uint32_t>(i));
        }
    }
}

TEST(DepthRegistration, BaselineShiftsByTheDisparity) {
    // Kinect-like 52 mm baseline: a point at depth z lands fx * 52 / z pixels to the right.
    const CameraModel d = camera(128, 96, 500.0);
    const CameraModel c = camera(160, 96, 500.0);
    RigidTransform t;
    t.translation_mm = {52.0, 0.0, 0.0};
    Rig rig(d, c, t);
    rig.fill(1000);  // disparity 26 px
    ASSERT_TRUE(rig.run());
    const int shift = 26 + 16;  // plus the principal point difference ((160 - 128) / 2)
    for (int v = 0; v < 96; v += 5) {
        for (int u = 0; u < 128; u += 3) {
            const std::uint8_t expected = u + shift < 160 ? rig.colourLabel(u + shift, v) : std::uint8_t{kLabelBackground};
            ASSERT_EQ(rig.reg.alignedLabels().at(u, v), expected) << u << "," << v;
        }
    }
    // Depth-frame XYZ does not move with the colour camera.
    EXPECT_NEAR(rig.reg.xyz().x_mm.at(0, 0), 1000.0 * (0 - 63.5) / 500.0, 1e-3);
    rig.fill(650);  // disparity 40 px: pixels near the right edge now fall outside the colour image
    auto s = rig.run();
    ASSERT_TRUE(s);
    EXPECT_EQ(rig.reg.alignedLabels().at(10, 10), rig.colourLabel(10 + 40 + 16, 10));
    EXPECT_EQ(rig.reg.alignedLabels().at(127, 10), kLabelBackground);
    EXPECT_GT(s->outsideColour, 0u);
    EXPECT_TRUE(hasDepth(rig.reg.xyz().z_mm.at(127, 10)));  // the point itself is valid
}

TEST(DepthRegistration, DistortionRoundTrip) {
    // Same distorted camera on both sides, identity transform: back-projection undistorts,
    // projection distorts again, so each depth pixel finds itself.
    const CameraModel cam = camera(96, 72, 80.0, {0.12, -0.25, 0.001, -0.002, 0.08});
    Rig rig(cam, cam, RigidTransform::identity());
    rig.fill(900);
    ASSERT_TRUE(rig.run());
    for (int v = 0; v < 72; ++v) {
        for (int u = 0; u < 96; ++u) {
            ASSERT_EQ(rig.reg.alignedLabels().at(u, v), rig.colourLabel(u, v)) << u << "," << v;
        }
    }
    // The stored point projects back onto its pixel.
    Eigen::Vector2d px;
    const auto xyz = rig.reg.xyz();
    ASSERT_TRUE(cam.project({xyz.x_mm.at(90, 3), xyz.y_mm.at(90, 3), xyz.z_mm.at(90, 3)}, px));
    EXPECT_NEAR(px.x(), 90.0, 1e-3);
    EXPECT_NEAR(px.y(), 3.0, 1e-3);
}

TEST(DepthRegistration, RangeLimitsAndZeroDepthAreBackground) {
    const CameraModel cam = camera(8, 2, 10.0);
    Rig rig(cam, cam, RigidTransform::identity());
    const std::uint16_t row[8] = {0, 549, 550, 551, 1199, 1200, 1201, 65535};
    for (int r = 0; r < 2; ++r) std::memcpy(rig.depthPixels.data() + 8 * r, row, sizeof row);
    auto s = rig.run();
    ASSERT_TRUE(s);
    EXPECT_EQ(s->noDepth, 2u);
    EXPECT_EQ(s->outOfRange, 6u);
    EXPECT_EQ(s->valid, 8u);
    for (int u = 0; u < 8; ++u) {
        const bool inside = row[u] >= 550 && row[u] <= 1200;
        EXPECT_EQ(hasDepth(rig.reg.xyz().z_mm.at(u, 0)), inside) << u;
        EXPECT_EQ(rig.reg.alignedLabels().at(u, 0), inside ? rig.colourLabel(u, 0) : std::uint8_t{kLabelBackground});
        if (!inside) {
            EXPECT_EQ(rig.reg.xyz().x_mm.at(u, 0), 0.0f);
            EXPECT_EQ(rig.reg.xyz().z_mm.at(u, 0), kNoDepth_mm);
        }
    }
}

TEST(DepthRegistration, RejectsWrongSizesAndBadConfiguration) {
    const CameraModel cam = camera(8, 4, 10.0);
    Rig rig(cam, cam, RigidTransform::identity());
    std::vector<std::uint16_t> small(16);
    auto bad = rig.reg.process(ConstDepthView::packed(small.data(), 4, 4),
                               ConstLabelView::packed(rig.labels.data(), 8, 4));
    ASSERT_FALSE(bad);
    EXPECT_STREQ(bad.error().message(), "registration: depth frame 8x4 expected, got 4x4");
    DepthRegistration other;
    Arena sizing = Arena::sizing();
    EXPECT_FALSE(other.configure({1200.0, 550.0}, cam, cam, RigidTransform::identity(), sizing));
    RigidTransform skew;
    skew.rotation(0, 1) = 0.5;
    EXPECT_FALSE(other.configure({}, cam, cam, skew, sizing));
    EXPECT_FALSE(other.process(ConstDepthView::packed(small.data(), 4, 4),
                               ConstLabelView::packed(rig.labels.data(), 8, 4)));
}

TEST(DepthRegistration, SizingPassMatches) {
    const CameraModel d = camera(512, 424, 365.0);
    const CameraModel c = camera(1920, 1080, 1060.0);
    Arena sizing = Arena::sizing();
    DepthRegistration a;
    ASSERT_TRUE(a.configure({}, d, c, RigidTransform::identity(), sizing));
    auto arena = Arena::create(sizing.used());
    ASSERT_TRUE(arena);
    DepthRegistration b;
    EXPECT_TRUE(b.configure({}, d, c, RigidTransform::identity(), *arena));
}

std::uint64_t hashFrame(const DepthRegistration& reg) {
    std::uint64_t h = 1469598103934665603ull;
    const auto mix = [&h](std::uint32_t v) { h = (h ^ v) * 1099511628211ull; };
    for (int v = 0; v < reg.height(); ++v) {
        for (int u = 0; u < reg.width(); ++u) {
            std::uint32_t bits[3];
            std::memcpy(&bits[0], &reg.xyz().x_mm.at(u, v), 4);
            std::memcpy(&bits[1], &reg.xyz().y_mm.at(u, v), 4);
            std::memcpy(&bits[2], &reg.xyz().z_mm.at(u, v), 4);
            for (auto b : bits) mix(b);
            mix(reg.alignedLabels().at(u, v));
        }
    }
    return h;
}

constexpr std::uint64_t kGoldenKinectHash = 0x62b71065e29c0f26ull;

// Kinect v2-like pair with distortion and a small rotation; golden hash computed on x86_64.
TEST(DepthRegistration, KinectFrameIsBitIdenticalEverywhereAndDoesNotAllocate) {
    CameraModel d = camera(512, 424, 365.1, {0.091, -0.271, 0.0005, -0.0003, 0.094});
    d.intrinsics.cx = 257.3;
    d.intrinsics.cy = 205.8;
    CameraModel c = camera(1920, 1080, 1060.7, {0.021, -0.034, 0.0002, 0.0001, 0.0});
    RigidTransform t;
    const double a = 0.01;  // small rotation about y, built without trigonometry
    t.rotation << std::sqrt(1 - a * a), 0, a, 0, 1, 0, -a, 0, std::sqrt(1 - a * a);
    t.translation_mm = {52.0, 1.5, -2.0};
    Rig rig(d, c, t);
    Random rng(8);
    for (auto& p : rig.depthPixels) p = static_cast<std::uint16_t>(rng.below(5) == 0 ? 0 : 450 + rng.below(900));
    for (auto& l : rig.labels) l = static_cast<std::uint8_t>(rng.below(3));
    ASSERT_TRUE(rig.run());
    test::AllocationGuard guard;
    for (int frame = 0; frame < 10; ++frame) ASSERT_TRUE(rig.run());
    EXPECT_EQ(guard.total(), 0u);
    const std::uint64_t h = hashFrame(rig.reg);
    std::printf("golden: registration hash %llx\n", static_cast<unsigned long long>(h));
    EXPECT_EQ(h, kGoldenKinectHash);
}

// The lane kernel against its scalar reference: every output plane, the projections and the
// counts identical, on random depth (zeros, out of range both ways, a width that leaves a tail of
// one to three pixels for the scalar finish) and on a generated scene-like frame, with and
// without distortion, a rotation and the label gather, over several frames (colourZ keeps what
// earlier frames wrote where a pixel has no projection, so repeated frames check that too).
struct KernelPair {
    Rig vector, scalar;
    KernelPair(const CameraModel& d, const CameraModel& c, const RigidTransform& t, bool gather)
        : vector(d, c, t, params(Kernel::kVector, gather)), scalar(d, c, t, params(Kernel::kScalar, gather)) {}
    static RegistrationParams params(Kernel k, bool gather) {
        RegistrationParams p;
        p.kernel = k;
        p.gatherLabels = gather;
        return p;
    }
    void expectEqual(const char* what) {
        auto a = vector.run();
        auto b = scalar.run();
        ASSERT_TRUE(a && b) << what;
        EXPECT_EQ(a->valid, b->valid) << what;
        EXPECT_EQ(a->noDepth, b->noDepth) << what;
        EXPECT_EQ(a->outOfRange, b->outOfRange) << what;
        EXPECT_EQ(a->outsideColour, b->outsideColour) << what;
        const int w = vector.reg.width(), h = vector.reg.height();
        for (int v = 0; v < h; ++v) {
            for (int u = 0; u < w; ++u) {
                const std::size_t i = static_cast<std::size_t>(v * w + u);
                ASSERT_EQ(std::memcmp(&vector.reg.xyz().x_mm.at(u, v), &scalar.reg.xyz().x_mm.at(u, v), 4), 0) << what << " " << u << "," << v;
                ASSERT_EQ(std::memcmp(&vector.reg.xyz().y_mm.at(u, v), &scalar.reg.xyz().y_mm.at(u, v), 4), 0) << what;
                ASSERT_EQ(std::memcmp(&vector.reg.xyz().z_mm.at(u, v), &scalar.reg.xyz().z_mm.at(u, v), 4), 0) << what;
                ASSERT_EQ(vector.reg.alignedLabels().at(u, v), scalar.reg.alignedLabels().at(u, v)) << what;
                ASSERT_EQ(vector.reg.colourPixels()[i], scalar.reg.colourPixels()[i]) << what << " " << u << "," << v;
                ASSERT_EQ(std::memcmp(&vector.reg.colourZ()[i], &scalar.reg.colourZ()[i], 4), 0) << what;
            }
        }
    }
};

TEST(DepthRegistration, VectorKernelEqualsScalarKernel) {
    RigidTransform t;
    const double a = 0.02;
    t.rotation << std::sqrt(1 - a * a), 0, a, 0, 1, 0, -a, 0, std::sqrt(1 - a * a);
    t.translation_mm = {52.0, 1.5, -2.0};
    const std::array<double, 5> kinectDepth = {0.091, -0.271, 0.0005, -0.0003, 0.094};
    const std::array<double, 5> kinectColour = {0.021, -0.034, 0.0002, 0.0001, 0.0};
    Random rng(31);
    for (const int width : {512, 509, 514, 3}) {
        for (const bool distorted : {true, false}) {
            for (const bool gather : {true, false}) {
                const int height = width == 3 ? 5 : 424;
                CameraModel d = camera(width, height, 365.1, distorted ? kinectDepth : std::array<double, 5>{});
                CameraModel c = camera(1920, 1080, 1060.7, distorted ? kinectColour : std::array<double, 5>{});
                KernelPair pair(d, c, distorted ? t : RigidTransform::identity(), gather);
                for (int frame = 0; frame < 3; ++frame) {
                    for (std::size_t i = 0; i < pair.vector.depthPixels.size(); ++i) {
                        const std::uint32_t r = rng.below(10);
                        const auto depth = static_cast<std::uint16_t>(
                            r == 0 ? 0 : (r == 1 ? rng.below(600) : (r == 2 ? 1150 + rng.below(200) : 500 + rng.below(800))));
                        pair.vector.depthPixels[i] = depth;
                        pair.scalar.depthPixels[i] = depth;
                    }
                    pair.expectEqual("random");
                }
                // A scene-like frame: a tilted plane with a nearer disc and a hole in it.
                for (int v = 0; v < height; ++v) {
                    for (int u = 0; u < width; ++u) {
                        const int du = u - width / 2, dv = v - height / 3;
                        int depth = 700 + u / 2 + v / 3;
                        if (du * du + dv * dv < 60 * 60) depth = 560 + (du + dv) / 4;
                        if (du * du + dv * dv < 10 * 10) depth = 0;
                        const auto i = static_cast<std::size_t>(v * width + u);
                        pair.vector.depthPixels[i] = static_cast<std::uint16_t>(depth);
                        pair.scalar.depthPixels[i] = static_cast<std::uint16_t>(depth);
                    }
                }
                pair.expectEqual("generated");
            }
        }
    }
}

}  // namespace
}  // namespace pickline::registration
