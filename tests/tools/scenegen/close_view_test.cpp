// The litchi close view: labels 4 (bunch) and 5 (bifurcate stem) where the truth says, hole-free
// bunches, every fork a stem_bifurcation of its bunch with the main one uppermost and the
// fruit-bearing stem above it, the stem measured by the depth camera, and the same bytes per seed.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <set>
#include <vector>

#include <gtest/gtest.h>

#include "algorithms/core/labels.hpp"
#include "tests/tools/scenegen/scenegen_test_support.hpp"
#include "tools/scenegen/close_labels.hpp"
#include "tools/scenegen/frame_renderer.hpp"
#include "tools/scenegen/replay_writer.hpp"
#include "tools/scenegen/scene_file.hpp"
#include "tools/scenegen/scene_builder.hpp"

namespace pickline::scenegen {
namespace {

struct Close {
    SceneParams params;
    SensorRig rig;
    RenderedFrame frame;
    int width = 0;
    int height = 0;
};

// Half the colour resolution; the view's own depth resolution.
Close render(std::uint64_t seed, bool faults = true) {
    Close c;
    c.params = defaultSceneParams(Crop::kLitchi, SensorKind::kD435i, View::kClose);
    c.params.colourWidth = 640;
    c.params.colourHeight = 360;
    c.params.faults = faults;
    c.rig = makeSensorRig(c.params, seed);
    c.frame = renderFrame(c.params, c.rig, seed, 0);
    c.width = c.rig.colour.intrinsics.width;
    c.height = c.rig.colour.intrinsics.height;
    return c;
}

const SceneObject& objectOf(const Close& c, int id) { return c.frame.scene.objects.at(static_cast<std::size_t>(id - 1)); }

std::vector<const SceneObject*> forksOf(const Close& c, int bunch) {
    std::vector<const SceneObject*> out;
    for (const SceneObject& o : c.frame.scene.objects) {
        if (o.kind == ObjectKind::kStemBifurcation && o.bunch == bunch) out.push_back(&o);
    }
    return out;
}

// The bunch the shot was taken of: its box centre nearest the optical axis.
const SceneObject& mainBunch(const Close& c) {
    const SceneObject* best = nullptr;
    double bestOff = 1e300;
    for (const SceneObject& o : c.frame.scene.objects) {
        if (o.kind != ObjectKind::kBunch) continue;
        const Vec3 m = lerp(o.boxMin_mm, o.boxMax_mm, 0.5);
        const double off = std::hypot(m.x / m.z, m.y / m.z);
        if (off < bestOff) {
            bestOff = off;
            best = &o;
        }
    }
    EXPECT_NE(best, nullptr);
    return *best;
}

constexpr std::uint64_t kSeeds[] = {31, 32, 33, 34, 35, 36};

TEST(CloseView, LabelsAndInstancesFollowTheTruthObjects) {
    for (std::uint64_t seed : kSeeds) {
        const Close c = render(seed);
        const RenderedFrame& f = c.frame;
        std::map<int, int> bunchPx, forkPx;
        for (std::size_t i = 0; i < f.labels.size(); ++i) {
            const std::uint16_t id = f.instances[i];
            if (f.labels[i] == kLabelBunch) {
                ASSERT_GT(id, 0u) << "seed " << seed << " pixel " << i;
                ASSERT_EQ(objectOf(c, id).kind, ObjectKind::kBunch) << "seed " << seed << " pixel " << i;
                ++bunchPx[id];
            } else if (f.labels[i] == kLabelStemBifurcation) {
                ASSERT_GT(id, 0u);
                ASSERT_EQ(objectOf(c, id).kind, ObjectKind::kStemBifurcation) << "seed " << seed << " pixel " << i;
                ++forkPx[id];
            } else {
                ASSERT_NE(f.labels[i], kLabelFruit) << "close-view fruits belong to a bunch";
                if (id > 0) {
                    EXPECT_EQ(objectOf(c, id).bunch, 0);
                }
            }
            // Every pixel showing a bunch's fruit or stems carries that bunch or one of its forks.
            const std::uint16_t shown = f.surfaceObjects[i];
            if (shown > 0 && objectOf(c, shown).bunch > 0) {
                const int bunch = objectOf(c, shown).bunch;
                const bool ok = id == bunch || (id > 0 && objectOf(c, id).kind == ObjectKind::kStemBifurcation &&
                                                objectOf(c, id).bunch == bunch) ||
                                (id > 0 && objectOf(c, id).kind == ObjectKind::kStemBifurcation &&
                                 objectOf(c, id).bunch != bunch);  // another bunch's fork drawn over it
                EXPECT_TRUE(ok) << "seed " << seed << " pixel " << i << " shows bunch " << bunch << " but is " << id;
            }
        }
        const SceneObject& main = mainBunch(c);
        EXPECT_GT(bunchPx[main.id], c.width * c.height / 20) << "seed " << seed;
        int mainForkPixels = 0;
        for (const SceneObject* fork : forksOf(c, main.id)) mainForkPixels += forkPx[fork->id];
        EXPECT_GT(mainForkPixels, 0) << "seed " << seed << ": no fork of the centre bunch labelled";
        // The truth lists every labelled fork, with its bunch.
        for (const auto& [id, px] : forkPx) {
            EXPECT_EQ(objectOf(c, id).kind, ObjectKind::kStemBifurcation);
            EXPECT_GT(objectOf(c, id).bunch, 0);
        }
    }
}

// 4-connected flood over the pixels outside bunch `b` (its label-4 pixels and its forks' label-5
// pixels) from the image border: what it cannot reach is a hole, and only another bunch may be one.
TEST(CloseView, BunchMasksHaveNoHoles) {
    for (std::uint64_t seed : kSeeds) {
        const Close c = render(seed);
        const RenderedFrame& f = c.frame;
        for (const SceneObject& o : f.scene.objects) {
            if (o.kind != ObjectKind::kBunch) continue;
            auto inBunch = [&](std::size_t i) {
                const std::uint16_t id = f.instances[i];
                return id == o.id || (id > 0 && objectOf(c, id).kind == ObjectKind::kStemBifurcation && objectOf(c, id).bunch == o.id);
            };
            std::vector<std::uint8_t> reached(f.instances.size(), 0);
            std::vector<std::size_t> stack;
            auto push = [&](int u, int v) {
                const std::size_t i = static_cast<std::size_t>(v * c.width + u);
                if (reached[i] != 0 || inBunch(i)) return;
                reached[i] = 1;
                stack.push_back(i);
            };
            for (int u = 0; u < c.width; ++u) {
                push(u, 0);
                push(u, c.height - 1);
            }
            for (int v = 0; v < c.height; ++v) {
                push(0, v);
                push(c.width - 1, v);
            }
            while (!stack.empty()) {
                const std::size_t i = stack.back();
                stack.pop_back();
                const int u = static_cast<int>(i % static_cast<std::size_t>(c.width));
                const int v = static_cast<int>(i / static_cast<std::size_t>(c.width));
                if (u > 0) push(u - 1, v);
                if (u + 1 < c.width) push(u + 1, v);
                if (v > 0) push(u, v - 1);
                if (v + 1 < c.height) push(u, v + 1);
            }
            int holes = 0;
            for (std::size_t i = 0; i < reached.size(); ++i) {
                if (reached[i] != 0 || inBunch(i)) continue;
                const std::uint16_t id = f.instances[i];
                const bool otherBunch = id > 0 && (objectOf(c, id).kind == ObjectKind::kBunch ||
                                                   objectOf(c, id).kind == ObjectKind::kStemBifurcation);
                holes += otherBunch ? 0 : 1;
            }
            EXPECT_EQ(holes, 0) << "seed " << seed << " bunch " << o.id;
        }
    }
}

TEST(CloseView, MainForkIsUppermostAndTheStemRisesAboveIt) {
    for (std::uint64_t seed : kSeeds) {
        const Close c = render(seed);
        for (const SceneObject& o : c.frame.scene.objects) {
            if (o.kind != ObjectKind::kBunch) continue;
            const SceneObject& stem = objectOf(c, objectOf(c, o.fruits.front()).branch);
            ASSERT_TRUE(stem.fruitBearing);
            EXPECT_EQ(stem.bunch, o.id);
            const std::vector<const SceneObject*> forks = forksOf(c, o.id);
            ASSERT_FALSE(forks.empty()) << "seed " << seed << " bunch " << o.id;
            const SceneObject* top = *std::min_element(forks.begin(), forks.end(), [](const SceneObject* a, const SceneObject* b) {
                return a->centre_mm.y < b->centre_mm.y;
            });
            // The uppermost fork is where the fruit-bearing stem ends: the main fork.
            EXPECT_LT(norm(top->centre_mm - stem.centreline.back()), 1e-9) << "seed " << seed;
            EXPECT_EQ(top->id, forks.front()->id) << "the main fork comes first";
            for (const SceneObject* fk : forks) {
                EXPECT_EQ(fk->branch, stem.id);
                if (fk != top) {
                    EXPECT_GT(fk->centre_mm.y, top->centre_mm.y + 1.0) << "seed " << seed;
                }
            }
            for (const Vec3& p : stem.centreline) EXPECT_LE(p.y, top->centre_mm.y + 1e-9) << "seed " << seed;
            // Truth: the stem's line is its visible centreline above the fork; the picking point on it.
            const ObjectTruth& t = c.frame.truth.objects.at(static_cast<std::size_t>(stem.id - 1));
            if (t.visibleCentreline.size() < 2) continue;
            EXPECT_LE(t.line.p1_mm.y, top->centre_mm.y + 1.0);
            EXPECT_LT(norm(nearestOnPolyline(stem.centreline, t.pickingPoint_mm) - t.pickingPoint_mm), 1e-9);
            EXPECT_GE(t.pickingPoint_mm.y, t.line.p0_mm.y - 1.0);
            EXPECT_LE(t.pickingPoint_mm.y, top->centre_mm.y);
        }
    }
}

// Every fruit hangs on a pedicel from a stem that is drawn: none floats where a stalk was dropped.
TEST(CloseView, EveryFruitHangsFromADrawnStalk) {
    // Geometry only: many seeds, built without rendering.
    const SceneParams params = defaultSceneParams(Crop::kLitchi, SensorKind::kD435i, View::kClose);
    for (std::uint64_t seed = 1; seed <= 200; ++seed) {
        Random random(seed);
        const Scene scene = buildScene(params, FieldOfView{0.69, 0.39}, random);
        int fruits = 0;
        for (const SceneObject& o : scene.objects) {
            if (o.kind != ObjectKind::kFruit) continue;
            ++fruits;
            const Capsule* pedicel = nullptr;
            for (const Capsule& k : scene.capsules) {
                if (k.object == o.branch && norm(k.b_mm - (o.centre_mm - o.pose * (0.9 * o.fruitRadius_mm))) < 1e-9) pedicel = &k;
            }
            ASSERT_NE(pedicel, nullptr) << "seed " << seed << " fruit " << o.id << " has no pedicel";
            bool attached = false;
            for (const Capsule& k : scene.capsules) {
                if (&k == pedicel || k.object != o.branch) continue;
                attached = attached || norm(k.a_mm - pedicel->a_mm) < 1e-9 || norm(k.b_mm - pedicel->a_mm) < 1e-9;
            }
            EXPECT_TRUE(attached) << "seed " << seed << " fruit " << o.id << " hangs from nothing";
        }
        EXPECT_GT(fruits, 0) << "seed " << seed;
    }
}

TEST(CloseView, CameraSitsAtTheMainBunchsViewpoint) {
    for (std::uint64_t seed : kSeeds) {
        const Close c = render(seed);
        const SceneObject& main = mainBunch(c);
        // The survey's viewpoint (close_viewpoint.hpp), missed by the aim error and the standoff spread.
        const double aim = c.params.closeAimError_mm;
        EXPECT_LE(std::fabs(main.approach_mm.x), aim + 1e-9) << "seed " << seed;
        EXPECT_LE(std::fabs(main.approach_mm.y), aim + 1e-9) << "seed " << seed;
        EXPECT_GE(main.boxMin_mm.z, c.params.distance_mm.lo - 1e-9);
        EXPECT_LE(main.boxMin_mm.z, c.params.distance_mm.hi + 1e-9);
        EXPECT_NEAR(main.approach_mm.z, main.boxMin_mm.z - kCloseShotDistance_mm, 1e-9);
        // The stem above the main fork is in the upper half of the colour image and has depth.
        const SceneObject& stem = objectOf(c, objectOf(c, main.fruits.front()).branch);
        const ObjectTruth& t = c.frame.truth.objects.at(static_cast<std::size_t>(stem.id - 1));
        ASSERT_GT(t.visiblePx, 0) << "seed " << seed;
        int above = 0, below = 0;
        for (const Vec3& p : t.visibleCentreline) {
            int u = 0, v = 0;
            ASSERT_TRUE(colourPixelOf(c.rig.colour, c.rig.trueColourFromDepth, p, u, v));
            (v < c.height / 2 ? above : below) += 1;
        }
        EXPECT_GT(above, 3 * below) << "seed " << seed;
        int valid = 0;
        for (std::size_t i = 0; i < c.frame.depth_mm.size(); ++i) {
            valid += c.frame.depthSurface.object[i] == stem.id && c.frame.depthFault[i] == kDepthValid ? 1 : 0;
        }
        EXPECT_GT(valid, 20) << "seed " << seed << ": the stem has no depth";
    }
}

TEST(CloseView, ForkQuadrilateralIsTwoThirdsUnbifurcated) {
    // A vertical parent stem above the junction at 150 mm, two daughters spreading below it.
    SceneObject fork;
    fork.kind = ObjectKind::kStemBifurcation;
    fork.centre_mm = {0.0, 0.0, 150.0};
    fork.forkRadius_mm = 1.5;
    for (int i = 0; i <= 10; ++i) fork.forkParent.push_back({0.0, -1.0 * i, 150.0});
    fork.forkDaughters = {{{0.0, 0.0, 150.0}, {-3.0, 4.0, 150.0}}, {{0.0, 0.0, 150.0}, {3.0, 4.0, 150.0}}};
    CameraModel colour;
    colour.intrinsics = {.width = 400, .height = 400, .fx = 600.0, .fy = 600.0, .cx = 200.0, .cy = 200.0};
    const ForkQuad q = forkQuad(fork, colour, Pose{});
    ASSERT_TRUE(q.valid);
    EXPECT_NEAR(q.ju, 200.0, 1e-9);
    EXPECT_NEAR(q.av, -1.0, 1e-12);  // up the parent is up the image
    EXPECT_NEAR(q.up_px, 40.0, 1e-9);
    EXPECT_NEAR(q.down_px, 20.0, 1e-9);
    // Wide enough for the daughters at 3 mm plus their radius: (3 + 1.5) * 4 px/mm + 1 px.
    EXPECT_NEAR(q.halfWidth_px, 19.0, 1e-9);
    int up = 0, down = 0;
    for (int v = 0; v < 400; ++v) {
        for (int u = 0; u < 400; ++u) {
            if (insideForkQuad(q, u, v)) (v < 200 ? up : down) += 1;
        }
    }
    EXPECT_NEAR(static_cast<double>(down) / static_cast<double>(up), 0.5, 0.03);
}

TEST(CloseView, DefaultsNeedNoSensorAndRefuseOtherCrops) {
    const Expected<SceneParams> p = loadSceneParams("", Crop::kLitchi, std::nullopt, View::kClose);
    ASSERT_TRUE(p.has_value()) << p.error().message();
    EXPECT_EQ(p->sensor, SensorKind::kD435i);
    EXPECT_EQ(p->depthWidth, 424);
    EXPECT_EQ(p->fault.minRange_mm, 105.0);
    const auto q = parseSceneText("[scene]\nview = \"close\"\n", "t.toml", Crop::kLitchi, std::nullopt);
    ASSERT_TRUE(q.has_value()) << q.error().message();
    EXPECT_EQ(q->sensor, SensorKind::kD435i);
    const auto g = loadSceneParams("", Crop::kGuava, SensorKind::kD435i, View::kClose);
    ASSERT_FALSE(g.has_value());
    EXPECT_NE(std::string(g.error().message()).find("view close is rendered for litchi only"), std::string::npos);
    const auto k = loadSceneParams("", Crop::kLitchi, SensorKind::kKinectV2, View::kClose);
    ASSERT_FALSE(k.has_value());
    EXPECT_NE(std::string(k.error().message()).find("d435i only"), std::string::npos);
}

TEST(CloseView, SameSeedSameBytes) {
    SceneParams p = defaultSceneParams(Crop::kLitchi, SensorKind::kD435i, View::kClose);
    p.colourWidth = 320;
    p.colourHeight = 180;
    test::ScratchDir a("close-a"), b("close-b"), other("close-other");
    ASSERT_TRUE(writeReplay(p, 5, 2, a.str()).has_value());
    ASSERT_TRUE(writeReplay(p, 5, 2, b.str()).has_value());
    ASSERT_TRUE(writeReplay(p, 6, 1, other.str()).has_value());
    const auto files = test::filesUnder(a.str());
    ASSERT_EQ(files.size(), 12u);
    for (const std::string& f : files) EXPECT_EQ(test::readBytes(a.str() + "/" + f), test::readBytes(b.str() + "/" + f)) << f;
    EXPECT_NE(test::readBytes(a.str() + "/frames/000000.truth.json"), test::readBytes(other.str() + "/frames/000000.truth.json"));
}

}  // namespace
}  // namespace pickline::scenegen
