#include <string>

#include <gtest/gtest.h>

#include "tools/evaluate/targets_file.hpp"
#include "tools/evaluate/truth.hpp"

namespace pickline {
namespace {

::testing::AssertionResult failsWith(const Error& error, const std::string& needle) {
    if (std::string(error.message()).find(needle) != std::string::npos) {
        return ::testing::AssertionSuccess();
    }
    return ::testing::AssertionFailure() << "message \"" << error.message() << "\" lacks \""
                                         << needle << "\"";
}

constexpr const char* kTruth = R"({ "frame": 4, "objects": [
  { "id": 1, "kind": "branch", "fruit_bearing": true,
    "line": { "p0_mm": [0, 0, 800], "p1_mm": [100, 0, 800] }, "picking_point_mm": [50, 0, 800],
    "visible_px": 812, "fruits": [7] },
  { "id": 7, "kind": "fruit", "centre_mm": [10, 20, 790], "radius_mm": 16.5, "branch": 1,
    "pose": [0, 1, 0], "visible_px": 950 },
  { "id": 20, "kind": "bunch", "box_min_mm": [0, 0, 780], "box_max_mm": [40, 40, 820],
    "fruits": [7], "approach_mm": [0, 0, -1] },
  { "id": 30, "kind": "stem_bifurcation", "centre_mm": [5, 5, 800], "bunch": 20 },
  { "id": 40, "kind": "leaf_cluster" } ] })";

TEST(TruthReader, ReadsEveryKind) {
    auto t = parseTruth(kTruth, "t.json");
    ASSERT_TRUE(t) << t.error().message();
    EXPECT_EQ(t->frame, 4);
    ASSERT_EQ(t->branches.size(), 1u);
    EXPECT_TRUE(t->branches[0].fruitBearing);
    EXPECT_EQ(t->branches[0].visible_px, 812);
    EXPECT_EQ(t->branches[0].p1_mm, Eigen::Vector3d(100, 0, 800));
    ASSERT_TRUE(t->branches[0].pickingPoint_mm);
    ASSERT_EQ(t->fruits.size(), 1u);
    EXPECT_DOUBLE_EQ(t->fruits[0].radius_mm, 16.5);
    EXPECT_EQ(t->fruits[0].branch.value_or(-1), 1);
    ASSERT_EQ(t->bunches.size(), 1u);
    ASSERT_EQ(t->stemBifurcations.size(), 1u);
    EXPECT_EQ(t->unknownObjects, 1);
}

struct BadTruth {
    const char* text;
    const char* needle;
};

TEST(TruthReader, MalformedFilesNameTheFileAndKey) {
    const BadTruth cases[] = {
        {"{ \"frame\": 0, \"objects\": [", "t.json: not valid JSON"},
        {"[]", "t.json: expected a JSON object"},
        {"{ \"objects\": [] }", "t.json: frame: missing"},
        {"{ \"frame\": 0.5, \"objects\": [] }", "t.json: frame: expected a whole number"},
        {"{ \"frame\": 0, \"objects\": {} }", "t.json: objects: expected an array"},
        {"{ \"frame\": 0, \"objects\": [ 3 ] }", "t.json: objects[0]: expected a JSON object"},
        {"{ \"frame\": 0, \"objects\": [ { \"kind\": \"fruit\" } ] }", "objects[0].id: missing"},
        {R"({ "frame": 0, "objects": [ { "id": 1, "kind": "fruit", "centre_mm": [1, 2],
             "radius_mm": 3, "visible_px": 1 } ] })",
         "t.json: objects[0].centre_mm: expected an array of 3 finite numbers"},
        {R"({ "frame": 0, "objects": [ { "id": 1, "kind": "fruit", "centre_mm": [1, 2, 3],
             "radius_mm": -3, "visible_px": 1 } ] })",
         "objects[0].radius_mm: -3 is not positive"},
        {R"({ "frame": 0, "objects": [ { "id": 1, "kind": "fruit", "centre_mm": [1, 2, 3],
             "radius_mm": 3 } ] })",
         "objects[0].visible_px: missing"},
        {R"({ "frame": 0, "objects": [ { "id": 1, "kind": "branch", "fruit_bearing": 1,
             "line": { "p0_mm": [0,0,0], "p1_mm": [1,0,0] }, "visible_px": 1 } ] })",
         "objects[0].fruit_bearing: expected true or false"},
        {R"({ "frame": 0, "objects": [ { "id": 1, "kind": "branch", "fruit_bearing": true,
             "line": { "p0_mm": [0,0,0], "p1_mm": ["x",0,0] }, "visible_px": 1 } ] })",
         "objects[0].line.p1_mm: expected an array of 3 finite numbers"},
        {R"({ "frame": 0, "objects": [ { "id": 1, "kind": "branch", "fruit_bearing": true,
             "line": { "p0_mm": [0,0,0], "p1_mm": [0,0,0] }, "visible_px": 1 } ] })",
         "objects[0].line: p0_mm equals p1_mm"},
        {R"({ "frame": 0, "objects": [ { "id": 1, "kind": "branch", "fruit_bearing": true,
             "line": { "p0_mm": [0,0,0], "p1_mm": [1,0,0] }, "visible_px": -2 } ] })",
         "objects[0].visible_px: negative"},
        {R"({ "frame": 0, "objects": [ { "id": 1, "kind": "bunch", "box_min_mm": [0,0,0],
             "box_max_mm": [1,1,1], "fruits": [1.5] } ] })",
         "objects[0].fruits: expected an array of whole numbers"},
    };
    for (const BadTruth& c : cases) {
        auto t = parseTruth(c.text, "t.json");
        ASSERT_FALSE(t) << c.text;
        EXPECT_TRUE(failsWith(t.error(), c.needle));
    }
}

TEST(TruthReader, MissingFileIsAnError) {
    auto t = readTruthFile("/nonexistent/frames/000000.truth.json");
    ASSERT_FALSE(t);
    EXPECT_TRUE(failsWith(t.error(), "/nonexistent/frames/000000.truth.json"));
}

TEST(TargetsReader, ReadsALineWithEveryList) {
    const std::string line =
        R"({ "frame": 3, "t_us": 100, "profile": "litchi_branch", "status": "ok",)"
        R"( "lines": [ { "id": 0, "p0_mm": [0,0,800], "p1_mm": [100,0,800],)"
        R"( "picking_point_mm": [50,0,800], "direction": [1,0,0], "confidence": 0.8, "support": 4 } ],)"
        R"( "fruits": [ { "id": 0, "centre_mm": [1,2,3], "radius_mm": 17.0, "pose": [0,0,1],)"
        R"( "branch": 0, "confidence": 0.9 } ],)"
        R"( "bunches": [ { "id": 0, "box_min_mm": [0,0,0], "box_max_mm": [1,1,1], "fruit_count": 2,)"
        R"( "order": 0, "approach_mm": [0,0,1] } ],)"
        R"( "stage_us": { "segmentation": 1200, "registration": 300 } })";
    auto f = parseTargetsLine(line, "t.jsonl:1");
    ASSERT_TRUE(f) << f.error().message();
    EXPECT_EQ(f->frame, 3);
    EXPECT_TRUE(f->ok);
    EXPECT_EQ(f->profile, "litchi_branch");
    ASSERT_EQ(f->lines.size(), 1u);
    EXPECT_EQ(f->lines[0].pickingPoint_mm.value(), Eigen::Vector3d(50, 0, 800));
    ASSERT_EQ(f->fruits.size(), 1u);
    EXPECT_DOUBLE_EQ(f->fruits[0].radius_mm.value(), 17.0);
    ASSERT_EQ(f->bunches.size(), 1u);
    ASSERT_EQ(f->stage_us.size(), 2u);
}

TEST(TargetsReader, ErrorFrameKeepsItsMessage) {
    auto f = parseTargetsLine(
        R"({ "frame": 1, "t_us": 0, "status": "error", "error": "depth frame 512x424 expected" })",
        "t.jsonl:2");
    ASSERT_TRUE(f) << f.error().message();
    EXPECT_FALSE(f->ok);
    EXPECT_EQ(f->error, "depth frame 512x424 expected");
}

TEST(TargetsReader, MalformedLinesNameFileLineAndKey) {
    const std::string text =
        "{ \"frame\": 0, \"t_us\": 0, \"status\": \"ok\" }\n"
        "\n"
        "{ \"frame\": 1, \"t_us\": 5, \"status\": \"ok\", \"lines\": [ { \"id\": 0, "
        "\"p0_mm\": [0,0,0] } ] }\n";
    auto frames = parseTargetsText(text, "run.jsonl");
    ASSERT_FALSE(frames);
    EXPECT_TRUE(failsWith(frames.error(), "run.jsonl:3: lines[0].p1_mm: missing"));

    struct Bad {
        const char* line;
        const char* needle;
    };
    const Bad cases[] = {
        {"{ \"frame\": 0, \"t_us\": 0, \"status\": \"ok\"", "x:1: not valid JSON"},
        {"{ \"t_us\": 0, \"status\": \"ok\" }", "x:1: frame: missing"},
        {"{ \"frame\": 0, \"t_us\": 0 }", "x:1: status: missing"},
        {"{ \"frame\": 0, \"t_us\": 0, \"status\": \"fine\" }", "neither \"ok\" nor \"error\""},
        {"{ \"frame\": 0, \"t_us\": 0, \"status\": \"error\" }", "x:1: error: missing"},
        {"{ \"frame\": 0, \"t_us\": 0, \"status\": \"ok\", \"fruits\": [ { \"id\": 0, "
         "\"centre_mm\": [0,0,0], \"pose\": [0,0,0] } ] }",
         "x:1: fruits[0].pose: zero vector"},
        {"{ \"frame\": 0, \"t_us\": 0, \"status\": \"ok\", \"lines\": [ { \"id\": 0, "
         "\"p0_mm\": [1,1,1], \"p1_mm\": [1,1,1] } ] }",
         "x:1: lines[0]: p0_mm equals p1_mm and there is no direction"},
        {"{ \"frame\": 0, \"t_us\": 0, \"status\": \"ok\", \"stage_us\": { \"seg\": \"fast\" } }",
         "x:1: stage_us.seg: expected a number"},
        {"{ \"frame\": 0, \"t_us\": 0, \"status\": \"ok\", \"lines\": 3 }",
         "x:1: lines: expected an array"},
    };
    for (const Bad& c : cases) {
        auto f = parseTargetsText(c.line, "x");
        ASSERT_FALSE(f) << c.line;
        EXPECT_TRUE(failsWith(f.error(), c.needle));
    }
}

TEST(TargetsReader, SameFrameTwiceIsAnError) {
    const std::string text =
        "{ \"frame\": 0, \"t_us\": 0, \"status\": \"ok\" }\n"
        "{ \"frame\": 0, \"t_us\": 0, \"status\": \"ok\" }\n";
    auto frames = parseTargetsText(text, "run.jsonl");
    ASSERT_FALSE(frames);
    EXPECT_TRUE(failsWith(frames.error(), "run.jsonl:2: frame 0 appears on an earlier line"));
}

TEST(TargetsReader, BlankLinesAndCarriageReturnsAreSkipped) {
    auto frames = parseTargetsText(
        "{ \"frame\": 2, \"t_us\": 0, \"status\": \"ok\" }\r\n\r\n"
        "{ \"frame\": 5, \"t_us\": 9, \"status\": \"ok\" }",
        "run.jsonl");
    ASSERT_TRUE(frames) << frames.error().message();
    ASSERT_EQ(frames->size(), 2u);
    EXPECT_EQ((*frames)[1].frame, 5);
    EXPECT_EQ((*frames)[1].lineNumber, 3);
}

}  // namespace
}  // namespace pickline
