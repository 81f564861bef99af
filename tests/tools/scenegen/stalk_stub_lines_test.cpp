// Citrus and guava scenes: fruit stalks and twigs seen through a gap of a pixel or two in the
// leaves, with a single centreline sample visible, must still get truth lines with two distinct
// ends as truth.json writes them, or pickline-evaluate refuses the frame ("p0_mm equals p1_mm").
// Full-size frames are rendered until such a stub appears, so the case (the single-sample
// widening of ground_truth.cpp, which every crop shares) is exercised for citrus; every visible
// branch of the frames rendered is checked.
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tools/scenegen/frame_renderer.hpp"
#include "tools/scenegen/ground_truth.hpp"

namespace pickline::scenegen {
namespace {

bool allWithin(const std::vector<Vec3>& points, double mm) {
    for (const Vec3& p : points) {
        if (norm(p - points.front()) > mm) return false;
    }
    return true;
}

// Renders frames 0, 1, ... of the sequence until one shows a branch whose visible centreline
// samples coincide (at most maxFrames); checks every visible branch's written line on the way.
// Returns the number of such stubs seen (the check fails through EXPECT_NE).
int oneSampleStubs(Crop crop, SensorKind sensor, std::uint64_t seed, int maxFrames) {
    const SceneParams params = defaultSceneParams(crop, sensor);
    const SensorRig rig = makeSensorRig(params, seed);
    int stubs = 0;
    for (int frame = 0; frame < maxFrames && stubs == 0; ++frame) {
        const RenderedFrame f = renderFrame(params, rig, seed, frame);
        const nlohmann::json written = nlohmann::json::parse(truthJson(f.truth));
        for (const ObjectTruth& t : f.truth.objects) {
            if (t.kind != ObjectKind::kBranch || t.visiblePx <= 0) continue;
            if (!t.visibleCentreline.empty() && allWithin(t.visibleCentreline, kMinTruthLine_mm)) ++stubs;
            for (const auto& o : written["objects"]) {
                if (o["id"].get<int>() != t.id) continue;
                EXPECT_NE(o["line"]["p0_mm"], o["line"]["p1_mm"])
                    << cropName(crop) << " " << sensorName(sensor) << " seed " << seed << " frame " << frame << " branch " << t.id << " ("
                    << t.visiblePx << " px, " << t.visibleCentreline.size() << " visible samples)";
            }
        }
    }
    return stubs;
}

TEST(StalkStubLines, CitrusStalkSeenAtOneSampleHasALine) {
    EXPECT_GE(oneSampleStubs(Crop::kCitrus, SensorKind::kD435i, 7101, 4), 1);  // seed 7101 frame 1 has one
}

TEST(StalkStubLines, GuavaTruthLinesHaveTwoEnds) {
    // Guava twigs are thicker: 40 frames of each sensor showed no single-sample stub, so this
    // checks the written lines of a few frames without asking for one.
    oneSampleStubs(Crop::kGuava, SensorKind::kD435i, 7101, 6);
    oneSampleStubs(Crop::kGuava, SensorKind::kKinectV2, 7102, 6);
}

}  // namespace
}  // namespace pickline::scenegen
