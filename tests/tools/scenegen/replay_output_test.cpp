// The written folder reads back through the replay readers: the format is the shared one.
#include <fstream>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "drivers/image_io/png.hpp"
#include "drivers/replay/replay_format.hpp"
#include "tests/tools/scenegen/scenegen_test_support.hpp"
#include "tools/scenegen/replay_writer.hpp"

namespace pickline::scenegen {
namespace {

TEST(ReplayOutput, ManifestCalibrationAndFramesReadBack) {
    test::ScratchDir dir("readback");
    const SceneParams p = test::smallParams(Crop::kGuava, SensorKind::kD435i);
    ASSERT_TRUE(writeReplay(p, 9, 3, dir.str()).has_value());

    const Expected<ReplayManifest> m = readManifest(dir.str());
    ASSERT_TRUE(m.has_value()) << m.error().message();
    EXPECT_EQ(m->crop, "guava");
    EXPECT_EQ(m->sensor, "d435i");
    EXPECT_EQ(m->view, "canopy");
    ASSERT_EQ(m->frames.size(), 3u);
    EXPECT_EQ(m->frames[2].t_us, 2 * 33333);
    EXPECT_EQ(m->frames[1].truth, "frames/000001.truth.json");

    const Expected<Calibration> c = readCalibration(dir.str() + "/calibration.json");
    ASSERT_TRUE(c.has_value()) << c.error().message();
    EXPECT_EQ(c->colour.intrinsics.width, 192);
    EXPECT_EQ(c->depth.intrinsics.width, 212);
    EXPECT_EQ(c->colourFromDepth.translation_mm.x(), 15.0);  // nominal, not the rendered pair

    std::vector<std::uint16_t> depth(212u * 120u);
    Expected<Arena> arena = Arena::create(8u << 20);
    ASSERT_TRUE(arena.has_value());
    auto reader = PngReader::create(*arena, 4u << 20, PngReader::scratchBytesFor(1024));
    ASSERT_TRUE(reader.has_value()) << reader.error().message();
    const Status s = reader->readGrey16((dir.str() + "/" + m->frames[0].depth).c_str(),
                                        Grey16View::packed(depth.data(), 212, 120));
    ASSERT_TRUE(s.has_value()) << s.error().message();
    int measured = 0;
    for (std::uint16_t d : depth) measured += d > 0 ? 1 : 0;
    EXPECT_GT(measured, 212 * 120 / 2);
}

TEST(ReplayOutput, TruthHasTheFormatsKeys) {
    test::ScratchDir dir("keys");
    ASSERT_TRUE(writeReplay(test::smallParams(Crop::kLitchi, SensorKind::kKinectV2), 4, 1, dir.str()).has_value());
    std::ifstream in(dir.str() + "/frames/000000.truth.json");
    const nlohmann::json truth = nlohmann::json::parse(in, nullptr, false);
    ASSERT_FALSE(truth.is_discarded());
    EXPECT_EQ(truth["frame"], 0);
    int branches = 0, fruits = 0;
    for (const auto& o : truth["objects"]) {
        ASSERT_TRUE(o.contains("id") && o.contains("kind") && o.contains("visible_px"));
        if (o["kind"] == "branch") {
            ++branches;
            EXPECT_TRUE(o.contains("fruit_bearing") && o.contains("line") && o.contains("fruits"));
            EXPECT_EQ(o["line"]["p0_mm"].size(), 3u);
            if (o["fruit_bearing"]) {
                EXPECT_TRUE(o.contains("picking_point_mm"));
            }
        } else {
            ASSERT_EQ(o["kind"], "fruit");
            ++fruits;
            EXPECT_TRUE(o.contains("centre_mm") && o.contains("radius_mm") && o.contains("branch") && o.contains("pose"));
            const double r = o["radius_mm"];
            EXPECT_GE(r, 12.0);
            EXPECT_LE(r, 20.0);
        }
    }
    EXPECT_GT(branches, 3);
    EXPECT_GE(fruits, 15);  // at least 3 bunches of at least 5
}

}  // namespace
}  // namespace pickline::scenegen
