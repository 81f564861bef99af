// The committed demo detector (models/det/demo-det.onnx, trained by tools/dettrain) loads through
// DnnDetector with its card and finds the litchi of far views it never saw: two D435i far frames
// rendered here (pickline-scenegen's library, seed 4243, neither a training nor an evaluation
// seed of tools/dettrain), truth boxes from the instance map as tools/dettrain/boxes.py makes
// them (fruits with >= 100 visible px), detections matched greedily at IoU 0.5.
#include <algorithm>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "algorithms/detection/dnn_detector.hpp"
#include "algorithms/detection/yolo_decoder.hpp"
#include "tests/support/files.hpp"
#include "tools/scenegen/frame_renderer.hpp"
#include "tools/scenegen/scene_params.hpp"
#include "tools/scenegen/sensor_rig.hpp"

namespace pickline::detection {
namespace {

constexpr std::int64_t kVisibleFloor = 100;  // tools/dettrain/boxes.py VISIBLE_FLOOR
constexpr std::uint64_t kSeed = 4243;
// Floors well under what the model measures on these frames (printed by the test; figures in
// models/det/README.md), far over what a broken model or card gives (none found).
constexpr double kRecallFloor = 0.6;     // measured 0.856 (154 of 180)
constexpr double kPrecisionFloor = 0.6;  // measured 0.824 (154 of 187)

struct Box {
    float x0, y0, x1, y1;
};

// Bounding boxes (edge coordinates) of the fruits with >= kVisibleFloor visible pixels.
std::vector<Box> truthBoxes(const scenegen::RenderedFrame& f, int width, int height) {
    std::map<int, Box> byId;
    for (const auto& o : f.truth.objects) {
        if (o.kind == scenegen::ObjectKind::kFruit && o.visiblePx >= kVisibleFloor) {
            byId[o.id] = Box{1e9f, 1e9f, -1e9f, -1e9f};
        }
    }
    for (int v = 0; v < height; ++v) {
        for (int u = 0; u < width; ++u) {
            auto it = byId.find(f.instances[static_cast<std::size_t>(v * width + u)]);
            if (it == byId.end()) continue;
            Box& b = it->second;
            b = Box{std::min(b.x0, float(u)), std::min(b.y0, float(v)), std::max(b.x1, float(u + 1)),
                    std::max(b.y1, float(v + 1))};
        }
    }
    std::vector<Box> out;
    for (const auto& [id, b] : byId) out.push_back(b);
    return out;
}

TEST(DemoDetector, LoadsWithItsCardAndFindsTheFruitOfUnseenFarViews) {
    auto det = DnnDetector::load(test::sourcePath("models/det/demo-det.onnx"));
    ASSERT_TRUE(det.has_value()) << det.error().message();
    EXPECT_EQ(det->card().classCount(), 1);

    const scenegen::SceneParams params =
        scenegen::defaultSceneParams(scenegen::Crop::kLitchi, scenegen::SensorKind::kD435i, scenegen::View::kFar);
    ASSERT_TRUE(scenegen::validateSceneParams(params).has_value());
    const scenegen::SensorRig rig = scenegen::makeSensorRig(params, kSeed);
    const int w = rig.colour.intrinsics.width, h = rig.colour.intrinsics.height;
    ASSERT_EQ(w, 1280);
    ASSERT_EQ(h, 720);

    Arena sizing = Arena::sizing();
    ASSERT_TRUE(det->configure(w, h, 256, sizing).has_value());
    auto arena = Arena::create(sizing.used());
    ASSERT_TRUE(arena.has_value());
    ASSERT_TRUE(det->configure(w, h, 256, *arena).has_value());
    std::vector<Detection> storage(256);
    FixedVector<Detection> out{std::span<Detection>(storage)};

    std::size_t truthCount = 0, found = 0, detections = 0;
    for (int frame = 0; frame < 2; ++frame) {
        const scenegen::RenderedFrame f = scenegen::renderFrame(params, rig, kSeed, frame);
        auto stats = det->detect(ConstColourView::packed(f.colour.data(), w, h), out);
        ASSERT_TRUE(stats.has_value()) << stats.error().message();
        const std::vector<Box> truth = truthBoxes(f, w, h);
        std::vector<bool> taken(truth.size(), false);
        for (const Detection& d : out.span()) {  // score order
            int best = -1;
            float bestIou = 0.5f;
            for (std::size_t t = 0; t < truth.size(); ++t) {
                const float iou = boxIou(d.x0_px, d.y0_px, d.x1_px, d.y1_px, truth[t].x0, truth[t].y0, truth[t].x1,
                                         truth[t].y1);
                if (!taken[t] && iou >= bestIou) {
                    bestIou = iou;
                    best = static_cast<int>(t);
                }
            }
            if (best >= 0) {
                taken[static_cast<std::size_t>(best)] = true;
                ++found;
            }
        }
        truthCount += truth.size();
        detections += out.size();
    }
    ASSERT_GT(truthCount, 50u);
    const double recall = double(found) / double(truthCount);
    const double precision = detections > 0 ? double(found) / double(detections) : 0.0;
    std::printf("demo detector on 2 far frames (seed %llu): %zu truth fruits, %zu detections, %zu matched: "
                "recall %.3f, precision %.3f (unmatched detections include fruits under %lld px)\n",
                static_cast<unsigned long long>(kSeed), truthCount, detections, found, recall, precision,
                static_cast<long long>(kVisibleFloor));
    EXPECT_GE(recall, kRecallFloor);
    EXPECT_GE(precision, kPrecisionFloor);
}

}  // namespace
}  // namespace pickline::detection
