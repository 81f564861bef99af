#include "tools/scenegen/scene_file.hpp"

#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/tools/scenegen/scenegen_test_support.hpp"
#include "tools/scenegen/frame_renderer.hpp"

namespace pickline::scenegen {
namespace {

using ::testing::HasSubstr;

// Two parameter sets are the same scene when a small frame renders to the same pixels and truth.
void expectSameScene(SceneParams a, SceneParams b) {
    for (SceneParams* p : {&a, &b}) {
        p->colourWidth = 96;
        p->colourHeight = 54;
        p->depthWidth = 64;
        p->depthHeight = 53;
    }
    const RenderedFrame fa = renderFrame(a, makeSensorRig(a, 5), 5, 0);
    const RenderedFrame fb = renderFrame(b, makeSensorRig(b, 5), 5, 0);
    EXPECT_TRUE(fa.colour == fb.colour);
    EXPECT_EQ(fa.depth_mm, fb.depth_mm);
    EXPECT_EQ(truthJson(fa.truth), truthJson(fb.truth));
}

TEST(SceneFile, CommittedDefaultFilesSayWhatTheBuiltInDefaultsSay) {
    for (Crop crop : {Crop::kLitchi, Crop::kGuava, Crop::kCitrus}) {
        for (SensorKind sensor : {SensorKind::kKinectV2, SensorKind::kD435i}) {
            const std::string path = test::sourceDir() + "/tools/scenegen/scenes/" + cropName(crop) + ".toml";
            const Expected<SceneParams> p = loadSceneParams(path, std::nullopt, sensor);
            ASSERT_TRUE(p.has_value()) << p.error().message();
            EXPECT_EQ(p->crop, crop);
            EXPECT_EQ(p->fault.noisePerM2_mm, defaultSceneParams(crop, sensor).fault.noisePerM2_mm);
            expectSameScene(*p, defaultSceneParams(crop, sensor));
        }
    }
}

TEST(SceneFile, OverridesOnlyWhatItNames) {
    const auto p = parseSceneText("[fruit]\nradius_mm = [14, 15.5]\n[camera]\ncolour_size = [320, 180]\n"
                                  "[faults]\nnoise_base_mm = 3\n",
                                  "t.toml", Crop::kLitchi, SensorKind::kD435i);
    ASSERT_TRUE(p.has_value()) << p.error().message();
    EXPECT_EQ(p->fruitRadius_mm.lo, 14.0);
    EXPECT_EQ(p->fruitRadius_mm.hi, 15.5);
    EXPECT_EQ(p->colourWidth, 320);
    EXPECT_EQ(p->fault.noiseBase_mm, 3.0);
    EXPECT_EQ(p->fault.noisePerM2_mm, 3.5);  // the D435i's own
    EXPECT_EQ(p->leaves, defaultSceneParams(Crop::kLitchi, SensorKind::kD435i).leaves);
}

TEST(SceneFile, ArgumentsWinOverTheFilesCropAndSensor) {
    const auto p = parseSceneText("[scene]\ncrop = \"guava\"\nsensor = \"d435i\"\n", "t.toml", Crop::kCitrus,
                                  std::nullopt);
    ASSERT_TRUE(p.has_value()) << p.error().message();
    EXPECT_EQ(p->crop, Crop::kCitrus);
    EXPECT_EQ(p->sensor, SensorKind::kD435i);
}

std::string errorOf(const std::string& text) {
    const auto p = parseSceneText(text, "bad.toml", Crop::kLitchi, SensorKind::kKinectV2);
    EXPECT_FALSE(p.has_value()) << text;
    return p.has_value() ? std::string() : std::string(p.error().message());
}

TEST(SceneFile, MistakesAreNamed) {
    EXPECT_THAT(errorOf("[fruit]\nradius = [1, 2]\n"), HasSubstr("[fruit] has no key 'radius' (line 2)"));
    EXPECT_THAT(errorOf("[fruits]\n"), HasSubstr("'fruits' (line 1) is not a scene table"));
    EXPECT_THAT(errorOf("[fruit]\nradius_mm = 12\n"), HasSubstr("radius_mm must be [low, high]"));
    EXPECT_THAT(errorOf("[fruit]\nradius_mm = [20, 12]\n"), HasSubstr("fruit radius_mm [20, 12]"));
    EXPECT_THAT(errorOf("[leaf]\ncount = \"many\"\n"), HasSubstr("count must be an integer"));
    EXPECT_THAT(errorOf("[faults]\nflying_probability = 1.5\n"), HasSubstr("flying_probability 1.5"));
    EXPECT_THAT(errorOf("[scene]\nlight = \"dusk\"\n"), HasSubstr("light 'dusk' unknown"));
    EXPECT_THAT(errorOf("[scene\n"), HasSubstr("bad.toml:1:"));
    EXPECT_THAT(errorOf("[camera]\ncolour_size = [320, 0]\n"), HasSubstr("width and height"));
}

TEST(SceneFile, TheViewPicksItsDefaultsBeforeTheFileOverrides) {
    auto p = parseSceneText("[scene]\nview = \"far\"\n[leaf]\ncount = 5\n", "t.toml", Crop::kLitchi,
                            SensorKind::kKinectV2);
    ASSERT_TRUE(p.has_value()) << p.error().message();
    EXPECT_EQ(p->view, View::kFar);
    EXPECT_EQ(p->distance_mm.lo, 800.0);  // litchi long-range survey
    EXPECT_EQ(p->distance_mm.hi, 1400.0);
    EXPECT_EQ(p->leaves, 5);
    p = parseSceneText("[scene]\nview = \"far\"\n", "t.toml", Crop::kLitchi, SensorKind::kKinectV2, View::kCanopy);
    ASSERT_TRUE(p.has_value());
    EXPECT_EQ(p->view, View::kCanopy);
    EXPECT_EQ(p->distance_mm.lo, 550.0);
    EXPECT_THAT(errorOf("[scene]\nview = \"close\"\n"), HasSubstr("view close is rendered for the d435i only"));
    EXPECT_THAT(errorOf("[scene]\nview = \"near\"\n"), HasSubstr("view 'near' unknown: use canopy, far or close"));
    const auto g = parseSceneText("", "t.toml", Crop::kGuava, SensorKind::kD435i, View::kFar);
    ASSERT_FALSE(g.has_value());
    EXPECT_THAT(g.error().message(), HasSubstr("view far is rendered for litchi only"));
}

TEST(SceneFile, CropAndSensorAreNeededSomewhere) {
    const auto p = parseSceneText("[fruit]\n", "t.toml", std::nullopt, SensorKind::kKinectV2);
    ASSERT_FALSE(p.has_value());
    EXPECT_THAT(p.error().message(), HasSubstr("no crop: give --crop or set crop in [scene]"));
    const auto q = loadSceneParams("/nonexistent/scene.toml", Crop::kLitchi, SensorKind::kKinectV2);
    ASSERT_FALSE(q.has_value());
    EXPECT_THAT(q.error().message(), HasSubstr("cannot be opened"));
}

}  // namespace
}  // namespace pickline::scenegen
