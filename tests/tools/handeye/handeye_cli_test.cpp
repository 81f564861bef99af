#include "tools/handeye/handeye_cli.hpp"

#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "firmware/config/config.hpp"
#include "tests/support/files.hpp"
#include "tests/tools/handeye/temp_dir.hpp"
#include "tools/handeye/board_detection.hpp"
#include "tools/handeye/capture_set.hpp"
#include "tools/handeye/corner_error.hpp"
#include "tools/handeye/pose_math.hpp"
#include "tools/handeye/simulation.hpp"

namespace pickline::handeye {
namespace {

using test::TempDir;

struct CliResult {
    int status = 0;
    std::string out;
    std::string err;
};

std::string readAll(std::FILE* f) {
    std::string s;
    std::rewind(f);
    char buf[4096];
    for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) s.append(buf, n);
    return s;
}

CliResult run(const std::vector<std::string>& args) {
    std::vector<const char*> argv{"pickline-handeye"};
    for (const std::string& a : args) argv.push_back(a.c_str());
    std::FILE* out = std::tmpfile();
    std::FILE* err = std::tmpfile();
    CliResult r;
    r.status = runHandEye(static_cast<int>(argv.size()), argv.data(), out, err);
    r.out = readAll(out);
    r.err = readAll(err);
    std::fclose(out);
    std::fclose(err);
    return r;
}

using ::pickline::test::readFile;

// A rendered capture set for the suite: the paper's 15 calibration views, 3 check views at 400 and
// at 1000 mm, the simulator's default noise. Tests that need no accuracy take a cheaper one.
SimulationParams fullSet() {
    SimulationParams p;
    p.seed = 42;
    p.checkViewsPerBand = 3;
    p.bands_mm = {400.0, 1000.0};
    p.render.supersample = 2;
    return p;
}

SimulationParams smallSet() {
    SimulationParams p;
    p.seed = 43;
    p.calibrationViews = 4;
    p.checkViews = false;
    p.render.supersample = 1;
    return p;
}

template <SimulationParams (*kParams)()>
class RenderedSet : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        dir_ = std::make_unique<TempDir>();
        auto truth = simulateCaptureSet(kParams(), dir_->path("set"));
        ASSERT_TRUE(truth.has_value()) << truth.error().message();
        truth_ = *truth;
    }
    static void TearDownTestSuite() { dir_.reset(); }

    // A copy of the set to spoil.
    std::string copyOfSet(const TempDir& into) const {
        const std::string copy = into.path("set");
        std::filesystem::copy(dir_->path("set"), copy, std::filesystem::copy_options::recursive);
        return copy;
    }

    static std::unique_ptr<TempDir> dir_;
    static CaptureTruth truth_;
};

template <SimulationParams (*kParams)()>
std::unique_ptr<TempDir> RenderedSet<kParams>::dir_;
template <SimulationParams (*kParams)()>
CaptureTruth RenderedSet<kParams>::truth_;

using HandEyeCli = RenderedSet<&fullSet>;
using HandEyeCliSmall = RenderedSet<&smallSet>;

TEST_F(HandEyeCli, CalibratesWithinBoundsAndWritesTheConfiguration) {
    TempDir work;
    const std::string config = work.path("pickline.toml");
    std::filesystem::copy_file("board/generic-aarch64/pickline.toml", config);
    const CliResult r =
        run({"calibrate", "--views", dir_->path("set"), "--truth", dir_->path("set/truth.toml"),
             "--method", "park", "--write-config", config});
    ASSERT_EQ(r.status, 0) << r.err;
    for (const char* method : {"tsai", "park", "horaud", "andreff", "daniilidis", "average"}) {
        EXPECT_NE(r.out.find(std::string("Table 1, ") + method), std::string::npos)
            << method << "\n"
            << r.out;
    }
    auto loaded = loadConfig(config.c_str());
    ASSERT_TRUE(loaded.has_value()) << loaded.error().message();
    ASSERT_TRUE(validateConfig(*loaded).has_value());
    const HandEyeConfig& h = loaded->handEye;
    EXPECT_EQ(h.to, HandEyeKind::kFlange);
    const RigidTransform written =
        fromQuaternionPose({h.qw, h.qx, h.qy, h.qz, h.x_mm, h.y_mm, h.z_mm});
    // 15 rendered views with 0.1 mm / 0.02 deg flange error and 2 grey levels of image noise: the
    // bounds of hand_eye_solvers_test.
    EXPECT_LT(rotationDifference_deg(truth_.flangeFromIr.rotation, written.rotation), 0.5);
    EXPECT_LT((truth_.flangeFromIr.translation_mm - written.translation_mm).norm(), 5.0);
}

TEST_F(HandEyeCli, CornerErrorOfTheTrueTransformIsBelowThePapersTable1) {
    auto set = readCaptureSet(dir_->path("set"));
    ASSERT_TRUE(set.has_value());
    std::vector<CheckObservation> checks;
    for (const CaptureView& v : set->views) {
        if (!set->isCheckView(v)) continue;
        const cv::Mat grey = cv::imread(dir_->path("set/" + v.colour), cv::IMREAD_UNCHANGED);
        const cv::Mat depth = cv::imread(dir_->path("set/" + v.depth), cv::IMREAD_UNCHANGED);
        auto obs = measureCheckView(grey, depth, set->board, *set->colourCamera, 5, v.colour);
        ASSERT_TRUE(obs.has_value()) << obs.error().message();
        obs->band_mm = v.band_mm;
        obs->baseFromFlange = v.baseFromFlange;
        checks.push_back(*obs);
    }
    const auto rows = cornerErrorByBand(checks, set->board.cornerCount(), truth_.flangeFromIr,
                                        *set->irFromColour);
    ASSERT_EQ(rows.size(), 2u);
    for (const BandError& b : rows) {
        const PaperBand* paper = paperBand(b.band_mm);
        ASSERT_NE(paper, nullptr);
        EXPECT_EQ(b.views, 3);
        EXPECT_EQ(b.corners, 88);
        EXPECT_GT(b.mean_mm, 0.0);  // noise is there
        EXPECT_LE(b.mean_mm, paper->mean_mm) << b.band_mm;
        EXPECT_LE(b.max_mm, paper->max_mm) << b.band_mm;
    }
    // The error grows with the distance, as the depth noise does.
    EXPECT_LT(rows[0].mean_mm, rows[1].mean_mm);
}

TEST_F(HandEyeCliSmall, PrintsTheBlockWithoutAConfigurationFile) {
    const CliResult r = run({"calibrate", "--views", dir_->path("set"), "--method", "tsai"});
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("[hand_eye]\nto = \"flange\"\nqw = "), std::string::npos) << r.out;
}

TEST_F(HandEyeCliSmall, MissingImageIsAClearError) {
    TempDir work;
    const std::string set = copyOfSet(work);
    std::filesystem::remove(set + "/ir/003.png");
    const CliResult r = run({"calibrate", "--views", set});
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.err.find("ir/003.png: missing"), std::string::npos) << r.err;
}

TEST_F(HandEyeCliSmall, BoardNotFoundIsAClearError) {
    TempDir work;
    const std::string set = copyOfSet(work);
    const cv::Mat blank(480, 848, CV_8UC1, cv::Scalar(100));
    ASSERT_TRUE(cv::imwrite(set + "/ir/002.png", blank));
    const CliResult r = run({"calibrate", "--views", set});
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.err.find("ir/002.png: board of 11 x 8 inner corners not found"), std::string::npos)
        << r.err;
}

TEST_F(HandEyeCliSmall, FewerThanThreePosesIsAClearError) {
    TempDir work;
    const std::string set = copyOfSet(work);
    auto views = readCaptureSet(set);
    ASSERT_TRUE(views.has_value());
    std::vector<CaptureView> kept;
    for (const CaptureView& v : views->views) {
        if (!views->isCalibrationView(v) || kept.size() < 2) kept.push_back(v);
    }
    views->views = kept;
    ASSERT_TRUE(writeCaptureSet(set, *views).has_value());
    const CliResult r = run({"calibrate", "--views", set});
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.err.find("2 calibration views"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("at least 3"), std::string::npos) << r.err;
}

TEST(HandEyeCliUsage, BadUsageExitsWithTwo) {
    EXPECT_EQ(run({}).status, 2);
    EXPECT_EQ(run({"survey"}).status, 2);
    EXPECT_EQ(run({"calibrate"}).status, 2);
    EXPECT_EQ(run({"calibrate", "--views", "x", "--method", "chen"}).status, 2);
    EXPECT_EQ(run({"calibrate", "--views", "x", "--depth-window", "4"}).status, 2);
    EXPECT_EQ(run({"simulate", "--out", "x", "--seed", "-3"}).status, 2);
    const CliResult missing = run({"calibrate", "--views", "/nonexistent/handeye"});
    EXPECT_EQ(missing.status, 1);
    EXPECT_NE(missing.err.find("views.toml: cannot open"), std::string::npos) << missing.err;
}

TEST(HandEyeCliSimulate, WritesAReadableSetFromTheSameSeedTwiceAlike) {
    TempDir a;
    TempDir b;
    for (const TempDir* d : {&a, &b}) {
        const CliResult r = run({"simulate", "--out", d->dir(), "--seed", "9", "--views", "3",
                                 "--no-check", "--supersample", "1"});
        ASSERT_EQ(r.status, 0) << r.err;
    }
    EXPECT_EQ(readFile(a.path("views.toml")), readFile(b.path("views.toml")));
    EXPECT_EQ(readFile(a.path("ir/002.png")), readFile(b.path("ir/002.png")));
    auto set = readCaptureSet(a.dir());
    ASSERT_TRUE(set.has_value()) << set.error().message();
    EXPECT_EQ(set->views.size(), 3u);
    EXPECT_FALSE(std::filesystem::exists(a.path("colour/000.png")));
}

}  // namespace
}  // namespace pickline::handeye
