#include "drivers/replay/replay_format.hpp"

#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/drivers/replay/replay_fixture.hpp"

namespace pickline {
namespace {

using test::readFile;
using test::TempDir;
using test::writeTextFile;
using Json = nlohmann::ordered_json;

class ReplayFormatTest : public ::testing::Test {
protected:
    void SetUp() override { manifest_ = test::writeReplayFixture(dir_.path(), spec_); }

    // Rewrites manifest.json (or calibration.json) after `edit` changed its parsed form.
    template <typename Edit>
    void editJson(const std::string& name, Edit edit) {
        Json j = Json::parse(readFile(dir_.file(name)));
        edit(j);
        writeTextFile(dir_.file(name), j.dump(2));
    }
    std::string manifestError() {
        auto m = readManifest(dir_.path());
        EXPECT_FALSE(m);
        return m ? std::string() : std::string(m.error().message());
    }
    std::string calibrationError() {
        auto c = readCalibration(dir_.file("calibration.json"));
        EXPECT_FALSE(c);
        return c ? std::string() : std::string(c.error().message());
    }

    TempDir dir_;
    test::ReplayFixtureSpec spec_;
    ReplayManifest manifest_;
};

TEST_F(ReplayFormatTest, ManifestRoundTrips) {
    auto m = readManifest(dir_.path());
    ASSERT_TRUE(m) << m.error().message();
    EXPECT_EQ(m->version, 1);
    EXPECT_EQ(m->crop, "litchi");
    EXPECT_EQ(m->sensor, "test-sensor");
    EXPECT_EQ(m->view, "canopy");
    EXPECT_EQ(m->generator, "replay fixture");
    EXPECT_EQ(m->calibration, "calibration.json");
    ASSERT_EQ(m->frames.size(), manifest_.frames.size());
    for (std::size_t i = 0; i < m->frames.size(); ++i) {
        EXPECT_EQ(m->frames[i].index, manifest_.frames[i].index);
        EXPECT_EQ(m->frames[i].t_us, manifest_.frames[i].t_us);
        EXPECT_EQ(m->frames[i].colour, manifest_.frames[i].colour);
        EXPECT_EQ(m->frames[i].labels, manifest_.frames[i].labels);
        EXPECT_EQ(m->frames[i].truth, "");
    }
}

TEST_F(ReplayFormatTest, ManifestTextKeepsTheDocumentedKeyOrderAndOmitsAbsentTruth) {
    const std::string text = readFile(dir_.file("manifest.json"));
    EXPECT_EQ(text.rfind("{\n  \"format\": \"pickline-replay\",\n  \"version\": 1,\n  \"crop\": \"litchi\"", 0), 0u)
        << text;
    EXPECT_EQ(text.find("\"truth\""), std::string::npos);
    EXPECT_NE(text.find("\"labels\": \"frames/000000.labels.png\""), std::string::npos);
    EXPECT_EQ(text.back(), '\n');
}

TEST_F(ReplayFormatTest, CalibrationRoundTripsExactly) {
    Calibration in = test::fixtureCalibration(spec_);
    in.colour.intrinsics.fx = 1060.123456789;
    in.colour.intrinsics.distortion = {0.1, -0.02, 0.001, -0.0005, 0.003};
    in.depth.depthUnit_mm = 0.25;
    const double a = 0.6, b = 0.8;  // an exact rotation about y
    in.colourFromDepth.rotation << a, 0, b, 0, 1, 0, -b, 0, a;
    in.colourFromDepth.translation_mm = {52.5, -1.25, 3.0};
    const std::string path = dir_.file("calibration.json");
    ASSERT_TRUE(writeCalibration(path, in));
    auto out = readCalibration(path);
    ASSERT_TRUE(out) << out.error().message();
    EXPECT_EQ(out->colour.intrinsics.fx, in.colour.intrinsics.fx);
    EXPECT_EQ(out->colour.intrinsics.distortion, in.colour.intrinsics.distortion);
    EXPECT_EQ(out->colour.intrinsics.width, spec_.colourWidth);
    EXPECT_EQ(out->depth.intrinsics.height, spec_.depthHeight);
    EXPECT_EQ(out->depth.depthUnit_mm, 0.25);
    EXPECT_EQ(out->colourFromDepth.rotation, in.colourFromDepth.rotation);
    EXPECT_EQ(out->colourFromDepth.translation_mm, in.colourFromDepth.translation_mm);
}

TEST_F(ReplayFormatTest, MissingManifestIsNotFoundAndNamesThePath) {
    TempDir empty;
    auto m = readManifest(empty.path());
    ASSERT_FALSE(m);
    EXPECT_EQ(m.error().code(), ErrorCode::kNotFound);
    EXPECT_NE(std::string(m.error().message()).find(empty.file("manifest.json")), std::string::npos);
    EXPECT_EQ(m.error().savedErrno(), ENOENT);
}

TEST_F(ReplayFormatTest, MalformedJsonIsAParseError) {
    writeTextFile(dir_.file("manifest.json"), "{ \"format\": \"pickline-replay\", ");
    auto m = readManifest(dir_.path());
    ASSERT_FALSE(m);
    EXPECT_EQ(m.error().code(), ErrorCode::kParse);
    EXPECT_NE(std::string(m.error().message()).find("not valid JSON"), std::string::npos);
    writeTextFile(dir_.file("manifest.json"), "");
    EXPECT_NE(manifestError().find("empty"), std::string::npos);
    writeTextFile(dir_.file("manifest.json"), "[1, 2]");
    EXPECT_NE(manifestError().find("top level must be a JSON object"), std::string::npos);
}

TEST_F(ReplayFormatTest, NewerVersionIsRefusedWithBothVersions) {
    editJson("manifest.json", [](Json& j) { j["version"] = 2; });
    const std::string e = manifestError();
    EXPECT_NE(e.find("replay format version 2 is newer than this pickline (1)"), std::string::npos) << e;
    editJson("manifest.json", [](Json& j) { j["version"] = 0; });
    EXPECT_NE(manifestError().find("version 0 is not valid"), std::string::npos);
}

// Table: each edit of a good manifest and the words its error must contain.
struct ManifestCase {
    const char* name;
    void (*edit)(Json&);
    const char* expect;
};

const ManifestCase kManifestCases[] = {
    {"format", [](Json& j) { j["format"] = "other"; }, "key \"format\" is \"other\""},
    {"no_crop", [](Json& j) { j.erase("crop"); }, "key \"crop\" is missing"},
    {"crop_type", [](Json& j) { j["crop"] = 3; }, "key \"crop\" must be a string, got number"},
    {"crop_value", [](Json& j) { j["crop"] = "apple"; }, "expected litchi, guava or citrus"},
    {"view_value", [](Json& j) { j["view"] = "sky"; }, "expected canopy, far or close"},
    {"version_type", [](Json& j) { j["version"] = "1"; }, "key \"version\" must be an integer, got string"},
    {"no_frames", [](Json& j) { j.erase("frames"); }, "key \"frames\" is missing"},
    {"frames_empty", [](Json& j) { j["frames"] = Json::array(); }, "holds no frames"},
    {"frames_type", [](Json& j) { j["frames"] = Json::object(); }, "key \"frames\" must be an array"},
    {"frame_type", [](Json& j) { j["frames"][1] = 7; }, "key \"frames[1]\" must be an object"},
    {"frame_colour", [](Json& j) { j["frames"][1].erase("colour"); }, "key \"frames[1].colour\" is missing"},
    {"frame_depth_type", [](Json& j) { j["frames"][2]["depth"] = true; },
     "key \"frames[2].depth\" must be a string, got boolean"},
    {"frame_t_us_float", [](Json& j) { j["frames"][0]["t_us"] = 1.5; },
     "key \"frames[0].t_us\" must be an integer, got number"},
    {"frame_labels_empty", [](Json& j) { j["frames"][0]["labels"] = ""; },
     "key \"frames[0].labels\" must not be empty"},
    {"t_us_order", [](Json& j) { j["frames"][3]["t_us"] = 0; }, "frames[3]: t_us 0 does not increase"},
    {"index_twice", [](Json& j) { j["frames"][2]["index"] = 1; }, "frames[2]: index 1 appears twice"},
    {"negative_index", [](Json& j) { j["frames"][2]["index"] = -4; }, "key \"frames[2].index\" is outside its range"},
};

TEST_F(ReplayFormatTest, EveryBadManifestKeyIsNamed) {
    const std::string good = readFile(dir_.file("manifest.json"));
    for (const ManifestCase& c : kManifestCases) {
        SCOPED_TRACE(c.name);
        writeTextFile(dir_.file("manifest.json"), good);
        editJson("manifest.json", c.edit);
        const std::string e = manifestError();
        EXPECT_NE(e.find(c.expect), std::string::npos) << e;
        EXPECT_NE(e.find("manifest.json"), std::string::npos) << e;
    }
}

struct CalibrationCase {
    const char* name;
    void (*edit)(Json&);
    const char* expect;
};

const CalibrationCase kCalibrationCases[] = {
    {"no_depth", [](Json& j) { j.erase("depth"); }, "key \"depth\" is missing"},
    {"fx", [](Json& j) { j["depth"].erase("fx"); }, "key \"depth.fx\" is missing"},
    {"width_type", [](Json& j) { j["colour"]["width"] = "32"; }, "key \"colour.width\" must be an integer"},
    {"width_zero", [](Json& j) { j["colour"]["width"] = 0; }, "key \"colour.width\" is outside its range"},
    {"unit", [](Json& j) { j["depth"].erase("depth_unit_mm"); }, "key \"depth.depth_unit_mm\" is missing"},
    {"distortion", [](Json& j) { j["colour"]["distortion"] = Json::array({0, 0, 0}); },
     "key \"colour.distortion\" must hold 5 numbers, has 3"},
    {"distortion_type", [](Json& j) { j["colour"]["distortion"][2] = "x"; },
     "key \"colour.distortion[2]\" must be a number"},
    {"rotation", [](Json& j) { j["depth_to_colour"]["rotation"][0] = 2.0; }, "not a proper rotation"},
    {"translation", [](Json& j) { j["depth_to_colour"].erase("translation_mm"); },
     "key \"depth_to_colour.translation_mm\" is missing"},
    {"focal", [](Json& j) { j["colour"]["fx"] = -5.0; }, "focal lengths"},
};

TEST_F(ReplayFormatTest, EveryBadCalibrationKeyIsNamed) {
    const std::string good = readFile(dir_.file("calibration.json"));
    for (const CalibrationCase& c : kCalibrationCases) {
        SCOPED_TRACE(c.name);
        writeTextFile(dir_.file("calibration.json"), good);
        editJson("calibration.json", c.edit);
        const std::string e = calibrationError();
        EXPECT_NE(e.find(c.expect), std::string::npos) << e;
        EXPECT_NE(e.find("calibration.json"), std::string::npos) << e;
    }
}

TEST_F(ReplayFormatTest, WritersRefuseWhatTheReadersWouldRefuse) {
    ReplayManifest bad = manifest_;
    bad.crop = "apple";
    auto s = writeManifest(dir_.path(), bad);
    ASSERT_FALSE(s);
    EXPECT_NE(std::string(s.error().message()).find("apple"), std::string::npos);
    bad = manifest_;
    bad.frames[1].t_us = bad.frames[0].t_us;
    EXPECT_FALSE(writeManifest(dir_.path(), bad));
    Calibration c = test::fixtureCalibration(spec_);
    c.depth.depthUnit_mm = 0.0;
    EXPECT_FALSE(writeCalibration(dir_.file("calibration.json"), c));
    EXPECT_FALSE(writeCalibration(dir_.file("no/such/dir/calibration.json"), test::fixtureCalibration(spec_)));
}

}  // namespace
}  // namespace pickline
