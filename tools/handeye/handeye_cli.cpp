#include "tools/handeye/handeye_cli.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <optional>
#include <string>
#include <system_error>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "tools/handeye/board_detection.hpp"
#include "tools/handeye/capture_set.hpp"
#include "tools/handeye/config_writer.hpp"
#include "tools/handeye/corner_error.hpp"
#include "tools/handeye/hand_eye_solvers.hpp"
#include "tools/handeye/pose_math.hpp"
#include "tools/handeye/simulation.hpp"

namespace pickline::handeye {

namespace {

constexpr const char* kUsage =
    "usage: pickline-handeye simulate --out DIR [--seed N] [--views N] [--views-per-band N] "
    "[--no-check]\n"
    "                                 [--flange-noise-mm X] [--flange-noise-deg X] [--image-noise "
    "X]\n"
    "                                 [--depth-noise-scale X] [--board-touch-mm X] "
    "[--board-touch-deg X]\n"
    "                                 [--supersample N]\n"
    "       pickline-handeye calibrate --views DIR [--truth FILE] [--method NAME] [--depth-window "
    "N]\n"
    "                                 [--write-config FILE]\n"
    "methods: tsai, park, horaud, andreff, daniilidis (OpenCV calibrateHandEye), average (paper "
    "eq. 3)\n";

constexpr int kExitFailed = 1;
constexpr int kExitUsage = 2;

int usage(std::FILE* err, const char* what) {
    std::fprintf(err, "pickline-handeye: %s\n%s", what, kUsage);
    return kExitUsage;
}

int failed(std::FILE* err, const Error& e) {
    std::fprintf(err, "pickline-handeye: %s\n", e.message());
    return kExitFailed;
}

bool parseDouble(const char* text, double& v) {
    char* end = nullptr;
    errno = 0;
    v = std::strtod(text, &end);
    return errno == 0 && end != text && *end == '\0' && std::isfinite(v);
}

bool parseInt(const char* text, long long lo, long long hi, long long& v) {
    char* end = nullptr;
    errno = 0;
    v = std::strtoll(text, &end, 10);
    return errno == 0 && end != text && *end == '\0' && v >= lo && v <= hi;
}

// --- simulate -----------------------------------------------------------------------------

int runSimulate(int argc, const char* const* argv, std::FILE* out, std::FILE* err) {
    SimulationParams p;
    std::string folder;
    for (int i = 2; i < argc; ++i) {
        const std::string flag = argv[i];
        if (flag == "--no-check") {
            p.checkViews = false;
            continue;
        }
        if (i + 1 >= argc) return usage(err, (flag + " needs a value").c_str());
        const char* value = argv[++i];
        long long n = 0;
        double x = 0.0;
        const bool isInt = parseInt(value, 0, 1000000000000LL, n);
        const bool isNum = parseDouble(value, x);
        auto badValue = [&]() {
            return usage(err, (flag + " " + value + ": not a valid value").c_str());
        };
        if (flag == "--out") {
            folder = value;
        } else if (flag == "--seed") {
            if (!isInt) return badValue();
            p.seed = static_cast<std::uint64_t>(n);
        } else if (flag == "--views") {
            if (!isInt) return badValue();
            p.calibrationViews = static_cast<int>(std::min(n, 100000LL));
        } else if (flag == "--views-per-band") {
            if (!isInt) return badValue();
            p.checkViewsPerBand = static_cast<int>(std::min(n, 100000LL));
        } else if (flag == "--supersample") {
            if (!isInt) return badValue();
            p.render.supersample = static_cast<int>(std::min(n, 1000LL));
        } else if (!isNum) {
            return usage(err, ("unknown flag " + flag + " or bad value " + value).c_str());
        } else if (flag == "--flange-noise-mm") {
            p.flangeNoise_mm = x;
        } else if (flag == "--flange-noise-deg") {
            p.flangeNoise_deg = x;
        } else if (flag == "--image-noise") {
            p.render.imageNoise = x;
        } else if (flag == "--depth-noise-scale") {
            p.depthNoiseScale = x;
        } else if (flag == "--board-touch-mm") {
            p.boardTouch_mm = x;
        } else if (flag == "--board-touch-deg") {
            p.boardTouch_deg = x;
        } else {
            return usage(err, ("unknown flag " + flag).c_str());
        }
    }
    if (folder.empty()) return usage(err, "simulate needs --out DIR");
    auto truth = simulateCaptureSet(p, folder);
    if (!truth) return failed(err, truth.error());
    const QuaternionPose q = toQuaternionPose(truth->flangeFromIr);
    std::fprintf(out,
                 "wrote %s: %d calibration views, %d check views; true flange_from_ir q (%.6f %.6f "
                 "%.6f %.6f) "
                 "t (%.3f %.3f %.3f) mm\n",
                 folder.c_str(), p.calibrationViews,
                 p.checkViews ? p.checkViewsPerBand * static_cast<int>(p.bands_mm.size()) : 0, q.qw,
                 q.qx, q.qy, q.qz, q.x_mm, q.y_mm, q.z_mm);
    return 0;
}

// --- calibrate ----------------------------------------------------------------------------

Expected<cv::Mat> readImage(const std::string& folder, const std::string& name, int type,
                            const CameraModel& camera) {
    const std::string path = folder + "/" + name;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) {
        return PICKLINE_FAIL(ErrorCode::kNotFound, "%s: missing (named in %s)", path.c_str(),
                             kViewsFile);
    }
    cv::Mat image;
    try {
        image = cv::imread(path, cv::IMREAD_UNCHANGED);
    } catch (const cv::Exception& e) {
        return PICKLINE_FAIL(ErrorCode::kParse, "%s: %s", path.c_str(), e.what());
    }
    if (image.empty())
        return PICKLINE_FAIL(ErrorCode::kFormat, "%s: not an image OpenCV can read", path.c_str());
    if (image.type() != type) {
        return PICKLINE_FAIL(ErrorCode::kFormat, "%s: %s expected", path.c_str(),
                             type == CV_8UC1 ? "8-bit grey" : "16-bit grey depth");
    }
    if (image.cols != camera.intrinsics.width || image.rows != camera.intrinsics.height) {
        return PICKLINE_FAIL(ErrorCode::kFormat, "%s: %dx%d expected (views.toml), got %dx%d",
                             path.c_str(), camera.intrinsics.width, camera.intrinsics.height,
                             image.cols, image.rows);
    }
    return image;
}

struct MethodOutcome {
    HandEyeMethod method;
    std::optional<RigidTransform> flangeFromIr;
    std::string why;  // when there is no result
};

struct CalibrateOptions {
    std::string folder;
    std::string truthPath;
    std::string configPath;
    HandEyeMethod method = HandEyeMethod::kPark;
    int depthWindow = 5;
};

void printTable1(std::FILE* out, const std::vector<BandError>& rows) {
    std::fprintf(out,
                 "  z (mm)  views  corners  reproj px  mean    max     std    | paper mean  max   "
                 "std  | at or below: "
                 "mean max std\n");
    for (const BandError& b : rows) {
        const PaperBand* paper = paperBand(b.band_mm);
        std::fprintf(out, "  %6.0f  %5d  %7d  %9.4f  %6.3f  %6.3f  %6.3f ", b.band_mm, b.views,
                     b.corners, b.reprojectionRms_px, b.mean_mm, b.max_mm, b.std_mm);
        if (paper == nullptr) {
            std::fprintf(out, "|  (not in the paper)   |\n");
            continue;
        }
        auto yes = [](bool atOrBelow) { return atOrBelow ? "yes" : "no"; };
        std::fprintf(out, "| %9.2f %5.2f %5.2f | %-3s  %-3s  %s\n", paper->mean_mm, paper->max_mm,
                     paper->std_mm, yes(b.mean_mm <= paper->mean_mm),
                     yes(b.max_mm <= paper->max_mm), yes(b.std_mm <= paper->std_mm));
    }
}

int runCalibrate(int argc, const char* const* argv, std::FILE* out, std::FILE* err) {
    CalibrateOptions o;
    for (int i = 2; i < argc; ++i) {
        const std::string flag = argv[i];
        if (i + 1 >= argc) return usage(err, (flag + " needs a value").c_str());
        const char* value = argv[++i];
        if (flag == "--views") {
            o.folder = value;
        } else if (flag == "--truth") {
            o.truthPath = value;
        } else if (flag == "--write-config") {
            o.configPath = value;
        } else if (flag == "--method") {
            auto m = parseMethod(value);
            if (!m) return usage(err, m.error().message());
            o.method = *m;
        } else if (flag == "--depth-window") {
            long long n = 0;
            if (!parseInt(value, 1, 31, n) || n % 2 == 0)
                return usage(err, "--depth-window: an odd number 1 to 31");
            o.depthWindow = static_cast<int>(n);
        } else {
            return usage(err, ("unknown flag " + flag).c_str());
        }
    }
    if (o.folder.empty()) return usage(err, "calibrate needs --views DIR");

    auto set = readCaptureSet(o.folder);
    if (!set) return failed(err, set.error());
    std::optional<CaptureTruth> truth;
    if (!o.truthPath.empty()) {
        auto t = readTruth(o.truthPath);
        if (!t) return failed(err, t.error());
        truth = *t;
    }

    // Board poses of the calibration views.
    std::vector<RigidTransform> baseFromFlange;
    std::vector<RigidTransform> cameraFromBoard;
    double rmsSum = 0.0;
    double rmsMax = 0.0;
    for (const CaptureView& v : set->views) {
        if (!set->isCalibrationView(v)) continue;
        auto image = readImage(o.folder, v.ir, CV_8UC1, set->irCamera);
        if (!image) return failed(err, image.error());
        const std::string what = o.folder + "/" + v.ir;
        auto corners = detectBoardCorners(*image, set->board, what);
        if (!corners) return failed(err, corners.error());
        auto pose = solveBoardPose(*corners, set->board, set->irCamera, what);
        if (!pose) return failed(err, pose.error());
        baseFromFlange.push_back(v.baseFromFlange);
        cameraFromBoard.push_back(pose->cameraFromBoard);
        rmsSum += pose->reprojectionRms_px;
        rmsMax = std::max(rmsMax, pose->reprojectionRms_px);
    }
    if (baseFromFlange.size() < kMinPoses) {
        return failed(
            err,
            Error::make(
                ErrorCode::kInvalidArgument,
                "%s: %zu calibration views (with an ir image): at least %zu robot poses needed",
                o.folder.c_str(), baseFromFlange.size(), kMinPoses));
    }
    std::fprintf(out, "calibration views: %zu, board reprojection RMS mean %.4f px, max %.4f px\n",
                 baseFromFlange.size(), rmsSum / static_cast<double>(baseFromFlange.size()),
                 rmsMax);

    std::vector<MethodOutcome> outcomes;
    for (HandEyeMethod m : kAllMethods) {
        MethodOutcome r{m, std::nullopt, {}};
        auto t = calibrateHandEye(m, baseFromFlange, cameraFromBoard, set->baseFromBoard);
        if (t) {
            r.flangeFromIr = *t;
        } else {
            r.why = t.error().message();
        }
        outcomes.push_back(r);
    }
    std::fprintf(out, "\ncamera (IR) to flange, per method%s:\n",
                 truth ? ", error against the truth" : "");
    for (const MethodOutcome& r : outcomes) {
        if (!r.flangeFromIr) {
            std::fprintf(out, "  %-10s  no result: %s\n", methodName(r.method), r.why.c_str());
            continue;
        }
        const QuaternionPose q = toQuaternionPose(*r.flangeFromIr);
        std::fprintf(out, "  %-10s  t (%9.3f %9.3f %9.3f) mm  q (%.6f %.6f %.6f %.6f)",
                     methodName(r.method), q.x_mm, q.y_mm, q.z_mm, q.qw, q.qx, q.qy, q.qz);
        if (truth) {
            std::fprintf(
                out, "  rotation %.4f deg  translation %.3f mm",
                rotationDifference_deg(truth->flangeFromIr.rotation, r.flangeFromIr->rotation),
                (truth->flangeFromIr.translation_mm - r.flangeFromIr->translation_mm).norm());
        }
        std::fprintf(out, "\n");
    }

    // Table 1 from the check views.
    std::vector<CheckObservation> checks;
    for (const CaptureView& v : set->views) {
        if (!set->isCheckView(v)) continue;
        auto grey = readImage(o.folder, v.colour, CV_8UC1, *set->colourCamera);
        if (!grey) return failed(err, grey.error());
        auto depth = readImage(o.folder, v.depth, CV_16UC1, *set->colourCamera);
        if (!depth) return failed(err, depth.error());
        auto obs = measureCheckView(*grey, *depth, set->board, *set->colourCamera, o.depthWindow,
                                    o.folder + "/" + v.colour);
        if (!obs) return failed(err, obs.error());
        obs->band_mm = v.band_mm;
        obs->baseFromFlange = v.baseFromFlange;
        checks.push_back(std::move(*obs));
    }
    if (!checks.empty()) {
        for (const MethodOutcome& r : outcomes) {
            if (!r.flangeFromIr) continue;
            std::fprintf(
                out,
                "\nTable 1, %s: corner error in the robot base (eq. 6-7), mm; depth window %dx%d\n",
                methodName(r.method), o.depthWindow, o.depthWindow);
            printTable1(out, cornerErrorByBand(checks, set->board.cornerCount(), *r.flangeFromIr,
                                               *set->irFromColour));
        }
    }

    const MethodOutcome& chosen = outcomes[static_cast<std::size_t>(o.method)];
    if (!chosen.flangeFromIr) {
        return failed(err,
                      Error::make(ErrorCode::kInvalidArgument, "method %s gave no transform: %s",
                                  methodName(o.method), chosen.why.c_str()));
    }
    const QuaternionPose q = toQuaternionPose(*chosen.flangeFromIr);
    if (set->irFromColour) {
        const QuaternionPose rgb =
            toQuaternionPose(chosen.flangeFromIr->compose(*set->irFromColour));
        std::fprintf(
            out,
            "\ncolour camera to flange (eq. 5, for colour-frame points), %s: t (%.3f %.3f %.3f) mm "
            "q (%.6f %.6f %.6f %.6f)\n",
            methodName(o.method), rgb.x_mm, rgb.y_mm, rgb.z_mm, rgb.qw, rgb.qx, rgb.qy, rgb.qz);
    }
    if (o.configPath.empty()) {
        std::fprintf(out,
                     "\n# %s, camera (depth frame) to flange; paste into the configuration:\n%s",
                     methodName(o.method), handEyeBlock(q).c_str());
        return 0;
    }
    if (auto s = rewriteHandEyeFile(o.configPath, q); !s) return failed(err, s.error());
    std::fprintf(out, "\nwrote [hand_eye] (%s) into %s\n", methodName(o.method),
                 o.configPath.c_str());
    return 0;
}

}  // namespace

int runHandEye(int argc, const char* const* argv, std::FILE* out, std::FILE* err) {
    if (argc < 2) return usage(err, "a command is needed");
    const std::string command = argv[1];
    if (command == "simulate") return runSimulate(argc, argv, out, err);
    if (command == "calibrate") return runCalibrate(argc, argv, out, err);
    if (command == "--help" || command == "-h") {
        std::fputs(kUsage, out);
        return 0;
    }
    return usage(err, ("unknown command " + command).c_str());
}

}  // namespace pickline::handeye
