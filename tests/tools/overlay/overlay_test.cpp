#include "tools/overlay/overlay_drawing.hpp"

#include <vector>

#include <gtest/gtest.h>

#include "drivers/image_io/png.hpp"
#include "tests/tools/evaluate/replay_folder.hpp"
#include "tools/evaluate/png_images.hpp"
#include "tools/overlay/overlay_cli.hpp"

namespace pickline {
namespace {

using V = Eigen::Vector3d;

// 640x480, f = 500 px, principal point (320, 240); identity depth-to-colour unless changed.
Calibration pinhole() {
    Calibration c;
    c.colour.intrinsics.width = 640;
    c.colour.intrinsics.height = 480;
    c.colour.intrinsics.fx = c.colour.intrinsics.fy = 500.0;
    c.colour.intrinsics.cx = 320.0;
    c.colour.intrinsics.cy = 240.0;
    c.depth = c.colour;
    return c;
}

struct Canvas {
    std::vector<Rgb8> pixels = std::vector<Rgb8>(640 * 480, Rgb8{0, 0, 0});
    ColourView view() { return ColourView::packed(pixels.data(), 640, 480); }
    Rgb8 at(int x, int y) const { return pixels[static_cast<std::size_t>(y * 640 + x)]; }
};

OverlayStyle noLegend() {
    OverlayStyle s;
    s.legend = false;
    return s;
}

TEST(Overlay, TrueLineIsYellowAndPredictedRedWhereTheyProject) {
    TruthFrame truth;
    TruthBranch b;
    b.fruitBearing = true;
    b.visible_px = 10;
    b.p0_mm = V(-100, 0, 1000);  // projects to u 270..370 on v = 240
    b.p1_mm = V(100, 0, 1000);
    truth.branches.push_back(b);
    TargetsFrame predicted;
    PredictedLine l;
    l.p0_mm = V(-100, 100, 1000);  // v = 290
    l.p1_mm = V(100, 100, 1000);
    predicted.lines.push_back(l);
    Canvas canvas;
    ASSERT_TRUE(drawOverlay(canvas.view(), pinhole(), &truth, &predicted, noLegend()));
    EXPECT_EQ(canvas.at(300, 240), kTruthColour);
    EXPECT_EQ(canvas.at(340, 240), kTruthColour);
    EXPECT_EQ(canvas.at(300, 290), kPredictedColour);
    EXPECT_EQ(canvas.at(300, 265), (Rgb8{0, 0, 0}));  // between them, nothing
    EXPECT_EQ(canvas.at(400, 240), (Rgb8{0, 0, 0}));  // beyond the truth's end
}

TEST(Overlay, ExtrinsicsMoveTheDrawing) {
    Calibration c = pinhole();
    c.colourFromDepth.translation_mm = V(100, 0, 0);  // +50 px at 1 m
    TargetsFrame predicted;
    PredictedLine l;
    l.p0_mm = V(-100, 0, 1000);
    l.p1_mm = V(0, 0, 1000);  // u 270..320 in depth frame terms, 320..370 in colour
    predicted.lines.push_back(l);
    Canvas canvas;
    ASSERT_TRUE(drawOverlay(canvas.view(), c, nullptr, &predicted, noLegend()));
    EXPECT_EQ(canvas.at(345, 240), kPredictedColour);
    EXPECT_EQ(canvas.at(290, 240), (Rgb8{0, 0, 0}));
}

TEST(Overlay, FruitIsACircleOfItsProjectedRadius) {
    TruthFrame truth;
    TruthFruit f;
    f.centre_mm = V(0, -100, 1000);  // (320, 190)
    f.radius_mm = 40.0;              // 20 px
    f.visible_px = 5;
    truth.fruits.push_back(f);
    Canvas canvas;
    OverlayStyle style = noLegend();
    style.thickness_px = 1;
    ASSERT_TRUE(drawOverlay(canvas.view(), pinhole(), &truth, nullptr, style));
    EXPECT_EQ(canvas.at(340, 190), kTruthColour);  // on the rim
    EXPECT_EQ(canvas.at(320, 210), kTruthColour);
    EXPECT_EQ(canvas.at(320, 190), kTruthColour);  // the centre dot
    EXPECT_EQ(canvas.at(331, 190), (Rgb8{0, 0, 0}));  // inside, off the rim and dot
}

TEST(Overlay, PointsBehindTheCameraAreSkipped) {
    TargetsFrame predicted;
    PredictedFruit f;
    f.centre_mm = V(0, 0, -500);
    f.radius_mm = 30.0;
    predicted.fruits.push_back(f);
    Canvas canvas;
    ASSERT_TRUE(drawOverlay(canvas.view(), pinhole(), nullptr, &predicted, noLegend()));
    for (const Rgb8& p : canvas.pixels) ASSERT_EQ(p, (Rgb8{0, 0, 0}));
}

TEST(Overlay, CommandLineWritesThePicture) {
    test::ReplayFolder folder;
    folder.addFrame(0, R"({ "frame": 0, "objects": [ { "id": 1, "kind": "branch",
        "fruit_bearing": true, "line": { "p0_mm": [-100, 0, 1000], "p1_mm": [100, 0, 1000] },
        "visible_px": 10 } ] })");
    folder.calibration = pinhole();
    folder.finish();
    std::vector<Rgb8> grey(640 * 480, Rgb8{40, 40, 40});
    ASSERT_TRUE(writePngRgb8(folder.path(folder.manifest.frames[0].colour).c_str(),
                             ConstColourView::packed(grey.data(), 640, 480)));
    folder.writeText("t.jsonl", R"({ "frame": 0, "t_us": 0, "status": "ok", "lines": [ { "id": 0,)"
                                R"( "p0_mm": [-100, 100, 1000], "p1_mm": [100, 100, 1000] } ] })"
                                "\n");
    const std::string out = folder.path("overlay.png");
    const auto r = test::runCli(runOverlay, {"--truth", folder.dir(), "--targets",
                                             folder.path("t.jsonl"), "--frame", "0", "--out", out});
    ASSERT_EQ(r.status, 0) << r.err;
    auto image = readColourPng(out);
    ASSERT_TRUE(image) << image.error().message();
    const auto at = [&](int x, int y) { return image->pixels[static_cast<std::size_t>(y * 640 + x)]; };
    EXPECT_EQ(at(300, 240), kTruthColour);
    EXPECT_EQ(at(300, 290), kPredictedColour);
    EXPECT_EQ(at(600, 400), (Rgb8{40, 40, 40}));
    EXPECT_EQ(at(8, 8), (Rgb8{0, 0, 0}));  // the legend's panel

    const auto missing = test::runCli(runOverlay, {"--truth", folder.dir(), "--frame", "7",
                                                   "--out", out});
    EXPECT_EQ(missing.status, 1);
    EXPECT_NE(missing.err.find("no frame 7"), std::string::npos) << missing.err;
    EXPECT_EQ(test::runCli(runOverlay, {"--truth", folder.dir()}).status, 2);
}

}  // namespace
}  // namespace pickline
