#include "tools/handeye/capture_set.hpp"

#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "tests/tools/handeye/temp_dir.hpp"
#include "tools/handeye/pose_math.hpp"
#include "tools/handeye/simulation.hpp"

namespace pickline::handeye {
namespace {

using test::TempDir;

CaptureSet sampleSet() {
    const SimulatedRig rig = makeSimulatedRig(21);
    CaptureSet set;
    set.board.cols = 9;
    set.board.rows = 6;
    set.board.square_mm = 24.5;
    set.irCamera = rig.ir;
    set.irCamera.intrinsics.distortion = {0.01, -0.002, 0.0003, -0.0004, 0.00005};
    set.colourCamera = rig.colour;
    set.irFromColour = rig.irFromColour;
    set.baseFromBoard = rig.baseFromBoard;
    Random random(4);
    for (int i = 0; i < 4; ++i) {
        CaptureView v;
        RigidTransform t;
        t.rotation = axisAngleRotation(randomUnitVector(random), random.uniform(-3.0, 3.0));
        t.translation_mm = {random.uniform(-900, 900), random.uniform(-900, 900),
                            random.uniform(0, 900)};
        v.baseFromFlange = t;
        if (i % 2 == 0) {
            v.ir = "ir/00" + std::to_string(i) + ".png";
        } else {
            v.colour = "colour/00" + std::to_string(i) + ".png";
            v.depth = "depth/00" + std::to_string(i) + ".png";
            v.band_mm = 400.0 + 100.0 * i;
        }
        set.views.push_back(v);
    }
    return set;
}

void expectSame(const RigidTransform& a, const RigidTransform& b) {
    EXPECT_LT(rotationDifference_deg(a.rotation, b.rotation), 1e-9);
    EXPECT_LT((a.translation_mm - b.translation_mm).norm(), 1e-9);
}

void writeFile(const std::string& path, const std::string& text) {
    std::ofstream(path, std::ios::binary) << text;
}

TEST(CaptureSet, RoundTripsThroughViewsToml) {
    TempDir dir;
    const CaptureSet set = sampleSet();
    ASSERT_TRUE(writeCaptureSet(dir.dir(), set).has_value());
    auto back = readCaptureSet(dir.dir());
    ASSERT_TRUE(back.has_value()) << back.error().message();
    EXPECT_EQ(back->board.cols, 9);
    EXPECT_EQ(back->board.rows, 6);
    EXPECT_EQ(back->board.square_mm, 24.5);
    EXPECT_EQ(back->irCamera.intrinsics.fx, set.irCamera.intrinsics.fx);
    EXPECT_EQ(back->irCamera.intrinsics.distortion, set.irCamera.intrinsics.distortion);
    ASSERT_TRUE(back->colourCamera && back->irFromColour && back->baseFromBoard);
    EXPECT_EQ(back->colourCamera->intrinsics.width, 1280);
    expectSame(*back->irFromColour, *set.irFromColour);
    expectSame(*back->baseFromBoard, *set.baseFromBoard);
    ASSERT_EQ(back->views.size(), set.views.size());
    for (std::size_t i = 0; i < set.views.size(); ++i) {
        EXPECT_EQ(back->views[i].ir, set.views[i].ir);
        EXPECT_EQ(back->views[i].colour, set.views[i].colour);
        EXPECT_EQ(back->views[i].depth, set.views[i].depth);
        EXPECT_EQ(back->views[i].band_mm, set.views[i].band_mm);
        expectSame(back->views[i].baseFromFlange, set.views[i].baseFromFlange);
    }
}

TEST(CaptureSet, TruthRoundTrips) {
    TempDir dir;
    const SimulatedRig rig = makeSimulatedRig(8);
    CaptureTruth truth{8, rig.flangeFromIr, rig.baseFromBoard};
    ASSERT_TRUE(writeTruth(dir.path("truth.toml"), truth).has_value());
    auto back = readTruth(dir.path("truth.toml"));
    ASSERT_TRUE(back.has_value()) << back.error().message();
    EXPECT_EQ(back->seed, 8u);
    expectSame(back->flangeFromIr, truth.flangeFromIr);
    expectSame(back->baseFromBoard, truth.baseFromBoard);
}

constexpr const char* kCamera =
    "[ir_camera]\nwidth = 848\nheight = 480\nfx = 424\nfy = 424\ncx = 423.5\ncy = 239.5\n";
constexpr const char* kPoseText =
    "{ qw = 1.0, qx = 0.0, qy = 0.0, qz = 0.0, x_mm = 0.0, y_mm = 0.0, z_mm = 0.0 }";

TEST(CaptureSet, BadFilesFailWithAReason) {
    const std::string board = "[board]\ncols = 11\nrows = 8\nsquare_mm = 20\n";
    const std::string view =
        std::string("[[view]]\nir = \"ir/000.png\"\nbase_from_flange = ") + kPoseText + "\n";
    const std::string cases[][2] = {
        {kCamera + view, "[board] missing"},
        {board + view, "[ir_camera]"},
        {board + kCamera, "no [[view]]"},
        {"[board]\ncols = 10\nrows = 8\nsquare_mm = 20\n" + std::string(kCamera) + view, "odd"},
        {board + kCamera + "[[view]]\nbase_from_flange = " + kPoseText + "\n", "names no image"},
        {board + kCamera + "[[view]]\nir = \"../x.png\"\nbase_from_flange = " + kPoseText + "\n",
         "inside the folder"},
        {board + kCamera +
             "[[view]]\nir = \"a.png\"\nbase_from_flange = { qw = 1.0, qx = 0.5, qy = 0.0, qz = "
             "0.0, "
             "x_mm = 0.0, y_mm = 0.0, z_mm = 0.0 }\n",
         "unit quaternion"},
        {board + kCamera + "[[view]]\nir = \"a.png\"\n", "pose table missing"},
        {board + kCamera +
             "[[view]]\ncolour = \"c.png\"\ndepth = \"d.png\"\nband_mm = 400\nbase_from_flange = " +
             kPoseText + "\n",
         "[colour_camera]"},
        {board + kCamera + "[[view\n", "views.toml:"},
    };
    for (const auto& c : cases) {
        TempDir dir;
        writeFile(dir.path("views.toml"), c[0]);
        auto set = readCaptureSet(dir.dir());
        ASSERT_FALSE(set.has_value()) << c[1];
        EXPECT_NE(std::string(set.error().message()).find(c[1]), std::string::npos)
            << "expected '" << c[1] << "' in: " << set.error().message();
    }
    TempDir empty;
    auto missing = readCaptureSet(empty.dir());
    ASSERT_FALSE(missing.has_value());
    EXPECT_NE(std::string(missing.error().message()).find("cannot open"), std::string::npos);
}

}  // namespace
}  // namespace pickline::handeye
