// Ground truth checked against the rendered pixels: every visible true twig has its pixels in the
// label and instance maps, its visible centreline lands on them, and the depth camera measures it
// wherever the fault model did not drop it on purpose; fruits likewise.
#include <cmath>
#include <cstdint>
#include <string>
#include <tuple>
#include <utility>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "tests/tools/scenegen/scenegen_test_support.hpp"
#include "tools/scenegen/frame_renderer.hpp"
#include "tools/scenegen/scene_builder.hpp"

namespace pickline::scenegen {
namespace {

struct Rendered {
    SceneParams params;
    SensorRig rig;
    RenderedFrame frame;
};

Rendered render(Crop crop, SensorKind sensor, bool faults, std::uint64_t seed, View view = View::kCanopy) {
    Rendered r;
    r.params = defaultSceneParams(crop, sensor, view);
    // A quarter of the colour resolution and the sensor's own depth resolution.
    r.params.colourWidth = sensor == SensorKind::kKinectV2 ? 480 : 640;
    r.params.colourHeight = sensor == SensorKind::kKinectV2 ? 270 : 360;
    r.params.faults = faults;
    r.rig = makeSensorRig(r.params, seed);
    r.frame = renderFrame(r.params, r.rig, seed, 0);
    return r;
}

// The colour pixel of a depth-frame point, through the core camera model (not the generator's own
// projection), with the extrinsics the frame was rendered with.
bool colourPixel(const Rendered& r, Vec3 p, int& u, int& v) {
    const Vec3 c = r.rig.trueColourFromDepth.apply(p);
    Eigen::Vector2d px;
    if (!r.rig.colour.project(Eigen::Vector3d(c.x, c.y, c.z), px)) return false;
    u = static_cast<int>(std::lround(px.x()));
    v = static_cast<int>(std::lround(px.y()));
    return u >= 0 && v >= 0 && u < r.rig.colour.intrinsics.width && v < r.rig.colour.intrinsics.height;
}

std::size_t colourIndex(const Rendered& r, int u, int v) {
    return static_cast<std::size_t>(v) * static_cast<std::size_t>(r.rig.colour.intrinsics.width) + static_cast<std::size_t>(u);
}

void checkBranchPixels(const Rendered& r, const ObjectTruth& t) {
    const RenderedFrame& f = r.frame;
    std::int64_t pixels = 0;
    for (std::size_t i = 0; i < f.instances.size(); ++i) {
        if (f.instances[i] != t.id) continue;
        ++pixels;
        ASSERT_EQ(f.labels[i], 2) << "branch " << t.id << " pixel " << i << " not labelled twig";
    }
    EXPECT_EQ(pixels, t.visiblePx) << "branch " << t.id;
    for (const Vec3& p : t.visibleCentreline) {
        int u = 0, v = 0;
        ASSERT_TRUE(colourPixel(r, p, u, v));
        EXPECT_EQ(f.instances[colourIndex(r, u, v)], t.id) << "branch " << t.id << " centreline at " << u << "," << v;
    }
    // The line spans exactly the visible centreline along its own direction.
    if (t.visibleCentreline.size() >= 2) {
        const Vec3 axis = t.line.p1_mm - t.line.p0_mm;
        const double len2 = dot(axis, axis);
        ASSERT_GT(len2, 0.0);
        double lo = 1e9, hi = -1e9;
        for (const Vec3& p : t.visibleCentreline) {
            const double s = dot(p - t.line.p0_mm, axis) / len2;
            lo = std::min(lo, s);
            hi = std::max(hi, s);
        }
        EXPECT_NEAR(lo, 0.0, 1e-6);
        EXPECT_NEAR(hi, 1.0, 1e-6);
        EXPECT_LE(t.line.p0_mm.y, t.line.p1_mm.y) << "p0 is the upper end";
    }
}

double nearestNeighbourZ(const SurfaceBuffer& s, std::size_t i) {
    const int u = static_cast<int>(i % static_cast<std::size_t>(s.width));
    const int v = static_cast<int>(i / static_cast<std::size_t>(s.width));
    double nearest = s.z_mm[i];
    for (const auto& [du, dv] : {std::pair{-1, 0}, std::pair{1, 0}, std::pair{0, -1}, std::pair{0, 1}}) {
        if (s.width > u + du && u + du >= 0 && s.height > v + dv && v + dv >= 0) {
            nearest = std::min(nearest, s.z_mm[s.index(u + du, v + dv)]);
        }
    }
    return nearest;
}

// Every depth pixel that sees object `id`: valid where the fault mask says valid (non-zero and
// within the noise bound of the true z), zero where it says dropped. Returns the pixel count.
int checkDepthOf(const Rendered& r, int id, int& valid) {
    const RenderedFrame& f = r.frame;
    int seen = 0;
    for (std::size_t i = 0; i < f.depth_mm.size(); ++i) {
        if (f.depthSurface.object[i] != id) continue;
        ++seen;
        const double z = f.depthSurface.z_mm[i];
        switch (f.depthFault[i]) {
            case kDepthValid:
                ++valid;
                EXPECT_NE(f.depth_mm[i], 0) << "object " << id << " depth pixel " << i << " wrongly missing";
                EXPECT_LE(std::fabs(f.depth_mm[i] - z), depthNoiseBound_mm(r.params.fault, r.params.light, z))
                    << "object " << id << " depth pixel " << i;
                break;
            case kDepthFlying: {
                // Only behind a depth edge, and measured between the two surfaces.
                const double nearer = nearestNeighbourZ(f.depthSurface, i);
                EXPECT_LT(nearer, z - r.params.fault.flyingJump_mm) << "object " << id << " flying pixel " << i;
                const double bound = depthNoiseBound_mm(r.params.fault, r.params.light, z);
                EXPECT_GE(f.depth_mm[i], nearer - bound);
                EXPECT_LE(f.depth_mm[i], z + bound);
                break;
            }
            default:
                EXPECT_EQ(f.depth_mm[i], 0) << "object " << id << " dropped pixel " << i << " has depth";
        }
    }
    return seen;
}

void checkFruit(const Rendered& r, const ObjectTruth& t) {
    const RenderedFrame& f = r.frame;
    std::int64_t pixels = 0;
    for (std::size_t i = 0; i < f.instances.size(); ++i) {
        if (f.instances[i] != t.id) continue;
        ++pixels;
        ASSERT_EQ(f.labels[i], 1) << "fruit " << t.id;
    }
    EXPECT_EQ(pixels, t.visiblePx) << "fruit " << t.id;
    EXPECT_NEAR(norm(t.pose), 1.0, 1e-9) << "fruit " << t.id;
    int u = 0, v = 0;
    if (t.visiblePx == 0 || !colourPixel(r, t.centre_mm, u, v)) return;
    // The centre shows the fruit, unless something nearer than the fruit's front hides it there.
    const std::size_t i = colourIndex(r, u, v);
    if (f.instances[i] != t.id) {
        const Vec3 c = r.rig.trueColourFromDepth.apply(t.centre_mm);
        EXPECT_LT(f.colourZ_mm[i], c.z - t.radius_mm * 0.5) << "fruit " << t.id << " centre pixel shows another object behind it";
    }
}

// A bunch box holds every one of its fruits, lists the fruits of one fruit-bearing branch, and its
// approach point is the close-shot distance in front of it on the line of sight.
void checkBunch(const Rendered& r, const ObjectTruth& t) {
    ASSERT_FALSE(t.fruits.empty());
    const ObjectTruth& first = r.frame.truth.objects[static_cast<std::size_t>(t.fruits.front() - 1)];
    const ObjectTruth& branch = r.frame.truth.objects[static_cast<std::size_t>(first.branch - 1)];
    EXPECT_EQ(branch.fruits, t.fruits);
    for (int id : t.fruits) {
        const ObjectTruth& f = r.frame.truth.objects[static_cast<std::size_t>(id - 1)];
        const double c[3] = {f.centre_mm.x, f.centre_mm.y, f.centre_mm.z};
        const double lo[3] = {t.boxMin_mm.x, t.boxMin_mm.y, t.boxMin_mm.z};
        const double hi[3] = {t.boxMax_mm.x, t.boxMax_mm.y, t.boxMax_mm.z};
        for (int k = 0; k < 3; ++k) {
            EXPECT_GE(c[k] - f.radius_mm, lo[k] - 1e-9) << "fruit " << id << " outside bunch " << t.id;
            EXPECT_LE(c[k] + f.radius_mm, hi[k] + 1e-9) << "fruit " << id << " outside bunch " << t.id;
        }
    }
    const Vec3 centre = lerp(t.boxMin_mm, t.boxMax_mm, 0.5);
    const Vec3 toBunch = centre - t.approach_mm;
    EXPECT_NEAR(norm(toBunch), 0.5 * (t.boxMax_mm.z - t.boxMin_mm.z) + kCloseShotDistance_mm, 1e-6);
    EXPECT_NEAR(dot(normalised(toBunch), normalised(centre)), 1.0, 1e-9);  // on the line of sight
}

// All the pixel checks of one frame; returns (visible fruit-bearing branches, thin-twig drops).
std::pair<int, int> checkFrame(const Rendered& r) {
    int visibleBearing = 0, depthSeen = 0, depthValid = 0, thinDropped = 0;
    for (const ObjectTruth& t : r.frame.truth.objects) {
        if (t.kind == ObjectKind::kBunch) {
            checkBunch(r, t);
        } else if (t.kind == ObjectKind::kFruit) {
            checkFruit(r, t);
            checkDepthOf(r, t.id, depthValid);
        } else {
            checkBranchPixels(r, t);
            if (t.fruitBearing && t.visiblePx > 0) ++visibleBearing;
            depthSeen += checkDepthOf(r, t.id, depthValid);
        }
    }
    for (std::uint8_t fault : r.frame.depthFault) thinDropped += fault == kDepthThinTwig ? 1 : 0;
    EXPECT_GT(depthSeen, 0);
    EXPECT_GT(depthValid, 0);
    return {visibleBearing, thinDropped};
}

class TruthVsPixels : public ::testing::TestWithParam<std::tuple<Crop, SensorKind>> {};

TEST_P(TruthVsPixels, EveryVisibleObjectIsWhereTruthSays) {
    const auto [crop, sensor] = GetParam();
    for (std::uint64_t seed : {11u, 12u}) {
        const Rendered r = render(crop, sensor, true, seed);
        const auto [visibleBearing, thinDropped] = checkFrame(r);
        EXPECT_GT(visibleBearing, 0) << "no visible fruit-bearing branch in seed " << seed;
        if (crop == Crop::kLitchi) {
            EXPECT_GT(thinDropped, 0) << "litchi twigs should lose some depth";
        }
    }
}

TEST_P(TruthVsPixels, WithoutFaultsEveryTwigPixelInRangeHasExactDepth) {
    const auto [crop, sensor] = GetParam();
    const Rendered r = render(crop, sensor, false, 11);
    const RenderedFrame& f = r.frame;
    int twigPixels = 0;
    for (std::size_t i = 0; i < f.depth_mm.size(); ++i) {
        const std::uint16_t id = f.depthSurface.object[i];
        if (id == 0) continue;
        const double z = f.depthSurface.z_mm[i];
        ASSERT_EQ(f.depthFault[i], kDepthValid);
        EXPECT_LE(std::fabs(f.depth_mm[i] - z), 0.5) << i;
        twigPixels += r.frame.scene.objects[id - 1u].kind == ObjectKind::kBranch ? 1 : 0;
    }
    EXPECT_GT(twigPixels, 0);
}

std::string paramName(const ::testing::TestParamInfo<TruthVsPixels::ParamType>& param) {
    std::string name = std::string(cropName(std::get<0>(param.param))) + "_" + sensorName(std::get<1>(param.param));
    for (char& c : name) c = c == '-' ? '_' : c;
    return name;
}

INSTANTIATE_TEST_SUITE_P(AllCropsBothSensors, TruthVsPixels,
                         ::testing::Combine(::testing::Values(Crop::kLitchi, Crop::kGuava, Crop::kCitrus),
                                            ::testing::Values(SensorKind::kKinectV2, SensorKind::kD435i)),
                         &paramName);

TEST(FarView, LitchiBunchBoxesAndPixelsOnBothSensors) {
    for (SensorKind sensor : {SensorKind::kKinectV2, SensorKind::kD435i}) {
        const Rendered r = render(Crop::kLitchi, sensor, true, 21, View::kFar);
        int bunches = 0, bearing = 0;
        for (const ObjectTruth& t : r.frame.truth.objects) {
            bunches += t.kind == ObjectKind::kBunch ? 1 : 0;
            bearing += t.kind == ObjectKind::kBranch && t.fruitBearing ? 1 : 0;
            if (t.kind == ObjectKind::kFruit) {
                EXPECT_GE(t.centre_mm.z, 800.0 - 100.0);  // survey distance, bunches spread around it
            }
        }
        EXPECT_EQ(bunches, bearing) << "one bunch per fruit-bearing branch";
        EXPECT_GT(checkFrame(r).first, 0);
    }
}

TEST(DepthFaults, NoiseGrowsWithDistanceSquared) {
    const FaultParams f = defaultSceneParams(Crop::kLitchi, SensorKind::kKinectV2).fault;
    const double s1 = depthNoiseSigma_mm(f, Light::kOvercast, 1000.0) - f.noiseBase_mm;
    const double s2 = depthNoiseSigma_mm(f, Light::kOvercast, 2000.0) - f.noiseBase_mm;
    EXPECT_NEAR(s2 / s1, 4.0, 1e-12);
    EXPECT_GT(depthNoiseSigma_mm(f, Light::kSunny, 1000.0), depthNoiseSigma_mm(f, Light::kOvercast, 1000.0));
}

TEST(DepthFaults, MeasuredNoiseFollowsTheModel) {
    // On valid pixels of a faulted frame, the spread of (measured - true) matches sigma(z).
    const Rendered r = render(Crop::kCitrus, SensorKind::kKinectV2, true, 3);
    const RenderedFrame& f = r.frame;
    double sumRatio2 = 0.0;
    int n = 0;
    for (std::size_t i = 0; i < f.depth_mm.size(); ++i) {
        if (f.depthFault[i] != kDepthValid) continue;
        const double z = f.depthSurface.z_mm[i];
        const double e = (f.depth_mm[i] - z) / depthNoiseSigma_mm(r.params.fault, r.params.light, z);
        sumRatio2 += e * e;
        ++n;
    }
    ASSERT_GT(n, 1000);
    EXPECT_NEAR(std::sqrt(sumRatio2 / n), 1.0, 0.1);
}

}  // namespace
}  // namespace pickline::scenegen
