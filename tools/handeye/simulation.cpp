#include "tools/handeye/simulation.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <system_error>

#include <Eigen/Geometry>

#include "drivers/image_io/png.hpp"
#include "tools/handeye/pose_math.hpp"
#include "tools/scenegen/fixed_trig.hpp"
#include "tools/scenegen/scene_params.hpp"
#include "tools/scenegen/sensor_rig.hpp"

namespace pickline::handeye {

namespace {

constexpr double kDegToRad = scenegen::kPi / 180.0;
constexpr int kPoseTries = 200;
constexpr double kImageMargin_px = 8.0;

bool insideImage(const CameraModel& camera, const Eigen::Vector3d& p_mm) {
    Eigen::Vector2d px;
    if (!camera.project(p_mm, px)) return false;
    return px.x() >= kImageMargin_px && px.y() >= kImageMargin_px &&
           px.x() <= static_cast<double>(camera.intrinsics.width - 1) - kImageMargin_px &&
           px.y() <= static_cast<double>(camera.intrinsics.height - 1) - kImageMargin_px;
}

std::string viewName(const char* folder, int index) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%s/%03d.png", folder, index);
    return buf;
}

}  // namespace

Status SimulationParams::validate() const noexcept {
    PICKLINE_TRY(board.validate());
    if (calibrationViews < 3 || calibrationViews > 500) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange, "%d calibration views: 3 to 500",
                             calibrationViews);
    }
    if (checkViewsPerBand < 2 || checkViewsPerBand > 500) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange, "%d check views per band: 2 to 500",
                             checkViewsPerBand);
    }
    if (bands_mm.empty())
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument, "no capturing distance");
    for (double b : bands_mm) {
        if (!(b >= 200.0 && b <= 3000.0)) {
            return PICKLINE_FAIL(ErrorCode::kOutOfRange, "capturing distance %g mm: 200 to 3000 mm",
                                 b);
        }
    }
    const struct {
        double v;
        double hi;
        const char* name;
    } bounded[] = {
        {maxTilt_deg, 60.0, "max tilt (deg)"},
        {maxRoll_deg, 180.0, "max roll (deg)"},
        {flangeNoise_mm, 50.0, "flange noise (mm)"},
        {flangeNoise_deg, 10.0, "flange noise (deg)"},
        {boardTouch_mm, 50.0, "board touch-up (mm)"},
        {boardTouch_deg, 10.0, "board touch-up (deg)"},
        {depthNoiseScale, 100.0, "depth noise scale"},
        {render.imageNoise, 100.0, "image noise"},
    };
    for (const auto& b : bounded) {
        if (!(b.v >= 0.0 && b.v <= b.hi)) {
            return PICKLINE_FAIL(ErrorCode::kOutOfRange, "%s %g: 0 to %g", b.name, b.v, b.hi);
        }
    }
    if (render.supersample < 1 || render.supersample > 16) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange, "supersample %d: 1 to 16", render.supersample);
    }
    return {};
}

SimulatedRig makeSimulatedRig(std::uint64_t seed) {
    scenegen::SceneParams scene =
        scenegen::defaultSceneParams(scenegen::Crop::kLitchi, scenegen::SensorKind::kD435i);
    scene.faults = false;
    const scenegen::SensorRig sensor = scenegen::makeSensorRig(scene, seed);
    SimulatedRig rig;
    rig.ir = sensor.depth;
    rig.colour = sensor.colour;
    // sensor_rig's extrinsics map depth (IR) points into the colour frame; eq. 4 is the inverse.
    RigidTransform colourFromIr;
    const scenegen::Pose& p = sensor.nominalColourFromDepth;
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c)
            colourFromIr.rotation(r, c) = p.rotation.m[static_cast<std::size_t>(r * 3 + c)];
    }
    colourFromIr.translation_mm = {p.translation_mm.x, p.translation_mm.y, p.translation_mm.z};
    rig.irFromColour = colourFromIr.inverse();

    Random random(seed ^ 0x68616e6465796521ULL);
    // The camera somewhere on the flange: a bracket turned up to 30 degrees about a random axis,
    // its origin up to 80 mm to the side and 40-140 mm out along the flange axis.
    rig.flangeFromIr.rotation =
        axisAngleRotation(randomUnitVector(random), random.uniform(0.0, 30.0) * kDegToRad);
    rig.flangeFromIr.translation_mm = {random.uniform(-80.0, 80.0), random.uniform(-80.0, 80.0),
                                       random.uniform(40.0, 140.0)};
    // The board flat about 600 mm in front of the robot, printed side up (board z down, into the
    // table), turned about the vertical.
    rig.baseFromBoard.rotation =
        axisAngleRotation(Eigen::Vector3d::UnitZ(), random.uniform(-20.0, 20.0) * kDegToRad) *
        axisAngleRotation(Eigen::Vector3d::UnitX(), scenegen::kPi);
    rig.baseFromBoard.translation_mm = {random.uniform(500.0, 700.0), random.uniform(-100.0, 100.0),
                                        0.0};
    return rig;
}

Expected<RigidTransform> randomBaseFromCamera(const SimulationParams& params,
                                              const RigidTransform& baseFromBoard,
                                              const CameraModel& camera, double height_mm,
                                              Random& random) {
    const CheckerBoard& board = params.board;
    const Eigen::Vector3d centre = baseFromBoard.apply(board.centre());
    const Eigen::Vector3d up =
        baseFromBoard.rotate(-Eigen::Vector3d::UnitZ());  // out of the printed side
    const double span = board.square_mm * static_cast<double>(board.rows) * 0.15;
    for (int attempt = 0; attempt < kPoseTries; ++attempt) {
        // Look at a point near the board centre from `height_mm` above the board, tilted and
        // turned.
        const Eigen::Vector3d target =
            centre + baseFromBoard.rotate(Eigen::Vector3d(random.uniform(-span, span),
                                                          random.uniform(-span, span), 0.0));
        const double tilt = random.uniform(0.0, params.maxTilt_deg) * kDegToRad;
        const double azimuth = random.uniform(0.0, 2.0 * scenegen::kPi);
        const double reach = height_mm * scenegen::fixedSin(tilt) / scenegen::fixedCos(tilt);
        const Eigen::Vector3d side = baseFromBoard.rotate(
            Eigen::Vector3d(scenegen::fixedCos(azimuth), scenegen::fixedSin(azimuth), 0.0));
        const Eigen::Vector3d position = target + height_mm * up + reach * side;
        const Eigen::Vector3d z = (target - position).normalized();
        // Image x along the board's x before the roll, so the board sits across the wide image.
        const Eigen::Vector3d boardX = baseFromBoard.rotate(Eigen::Vector3d::UnitX());
        const Eigen::Vector3d x0 = (boardX - boardX.dot(z) * z).normalized();
        const double roll = random.uniform(-params.maxRoll_deg, params.maxRoll_deg) * kDegToRad;
        const Eigen::Vector3d x = axisAngleRotation(z, roll) * x0;
        RigidTransform baseFromCamera;
        baseFromCamera.rotation.col(0) = x;
        baseFromCamera.rotation.col(1) = z.cross(x);
        baseFromCamera.rotation.col(2) = z;
        baseFromCamera.translation_mm = position;
        const RigidTransform cameraFromBoard = baseFromCamera.inverse().compose(baseFromBoard);
        bool visible = true;
        for (const Eigen::Vector3d& corner : board.outline()) {
            if (!insideImage(camera, cameraFromBoard.apply(corner))) {
                visible = false;
                break;
            }
        }
        if (visible) return baseFromCamera;
    }
    return PICKLINE_FAIL(
        ErrorCode::kOutOfRange,
        "no camera pose at %g mm shows the whole %g mm board: try a smaller board or "
        "a larger distance",
        height_mm, board.square_mm * static_cast<double>(board.cols + 1));
}

Expected<CaptureTruth> simulateCaptureSet(const SimulationParams& params,
                                          const std::string& folder) {
    PICKLINE_TRY(params.validate());
    std::error_code ec;
    for (const char* sub : {"ir", "colour", "depth"}) {
        std::filesystem::create_directories(std::filesystem::path(folder) / sub, ec);
        if (ec) {
            return PICKLINE_FAIL(ErrorCode::kIo, "%s/%s: cannot create the folder: %s",
                                 folder.c_str(), sub, ec.message().c_str());
        }
    }
    const SimulatedRig rig = makeSimulatedRig(params.seed);
    Random random(params.seed);

    CaptureSet set;
    set.board = params.board;
    set.irCamera = rig.ir;
    set.colourCamera = rig.colour;
    set.irFromColour = rig.irFromColour;
    set.baseFromBoard = rig.baseFromBoard.compose(
        randomPerturbation(random, params.boardTouch_deg, params.boardTouch_mm));
    const RigidTransform irFromFlange = rig.flangeFromIr.inverse();

    scenegen::FaultParams depthNoise =
        scenegen::defaultSceneParams(scenegen::Crop::kLitchi, scenegen::SensorKind::kD435i).fault;
    depthNoise.noiseBase_mm *= params.depthNoiseScale;
    depthNoise.noisePerM2_mm *= params.depthNoiseScale;

    const double lo = params.bands_mm.front();
    const double hi = params.bands_mm.back();
    for (int i = 0; i < params.calibrationViews; ++i) {
        const double height =
            lo + (hi - lo) * static_cast<double>(i) /
                     static_cast<double>(std::max(1, params.calibrationViews - 1));
        auto baseFromIr = randomBaseFromCamera(params, rig.baseFromBoard, rig.ir, height, random);
        if (!baseFromIr) return std::unexpected(baseFromIr.error());
        const RigidTransform irFromBoard = baseFromIr->inverse().compose(rig.baseFromBoard);
        CaptureView view;
        view.ir = viewName("ir", i);
        view.baseFromFlange =
            baseFromIr->compose(irFromFlange)
                .compose(randomPerturbation(random, params.flangeNoise_deg, params.flangeNoise_mm));
        const std::vector<std::uint8_t> image =
            renderBoard(params.board, rig.ir, irFromBoard, params.render, random);
        PICKLINE_TRY(writePngGrey8((folder + "/" + view.ir).c_str(),
                                   ConstLabelView::packed(image.data(), rig.ir.intrinsics.width,
                                                          rig.ir.intrinsics.height)));
        set.views.push_back(view);
    }
    if (params.checkViews) {
        const RigidTransform colourFromIr = rig.irFromColour.inverse();
        int index = 0;
        for (double band : params.bands_mm) {
            for (int i = 0; i < params.checkViewsPerBand; ++i, ++index) {
                // The colour camera's pose sets the height: Table 1 measures in its frame (eq. 6).
                auto baseFromColour =
                    randomBaseFromCamera(params, rig.baseFromBoard, rig.colour, band, random);
                if (!baseFromColour) return std::unexpected(baseFromColour.error());
                const RigidTransform baseFromIr = baseFromColour->compose(colourFromIr);
                const RigidTransform colourFromBoard =
                    baseFromColour->inverse().compose(rig.baseFromBoard);
                CaptureView view;
                view.colour = viewName("colour", index);
                view.depth = viewName("depth", index);
                view.band_mm = band;
                view.baseFromFlange =
                    baseFromIr.compose(irFromFlange)
                        .compose(randomPerturbation(random, params.flangeNoise_deg,
                                                    params.flangeNoise_mm));
                const std::vector<std::uint8_t> image =
                    renderBoard(params.board, rig.colour, colourFromBoard, params.render, random);
                const std::vector<std::uint16_t> depth =
                    renderBoardDepth(params.board, rig.colour, colourFromBoard,
                                     params.depthNoiseScale > 0.0 ? &depthNoise : nullptr, random);
                const int w = rig.colour.intrinsics.width;
                const int h = rig.colour.intrinsics.height;
                PICKLINE_TRY(writePngGrey8((folder + "/" + view.colour).c_str(),
                                           ConstLabelView::packed(image.data(), w, h)));
                PICKLINE_TRY(writePngGrey16((folder + "/" + view.depth).c_str(),
                                            ConstGrey16View::packed(depth.data(), w, h)));
                set.views.push_back(view);
            }
        }
    }
    PICKLINE_TRY(writeCaptureSet(folder, set));
    CaptureTruth truth;
    truth.seed = params.seed;
    truth.flangeFromIr = rig.flangeFromIr;
    truth.baseFromBoard = rig.baseFromBoard;
    PICKLINE_TRY(writeTruth(folder + "/" + kTruthFile, truth));
    return truth;
}

}  // namespace pickline::handeye
