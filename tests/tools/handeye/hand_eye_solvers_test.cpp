#include "tools/handeye/hand_eye_solvers.hpp"

#include <vector>

#include <gtest/gtest.h>

#include "tools/handeye/board_detection.hpp"
#include "tools/handeye/pose_math.hpp"
#include "tools/handeye/simulation.hpp"

namespace pickline::handeye {
namespace {

struct Views {
    SimulatedRig rig;
    std::vector<RigidTransform> baseFromFlange;
    std::vector<RigidTransform> irFromBoard;
};

// Calibration views without images: the board corners projected exactly, then moved by
// `pixelNoise` (sigma, px); the flange poses with the given error; the board pose through solvePnP.
Views makeViews(std::uint64_t seed, int count, double pixelNoise, double flangeNoise_mm,
                double flangeNoise_deg) {
    Views v;
    v.rig = makeSimulatedRig(seed);
    SimulationParams params;
    Random random(seed + 100);
    for (int i = 0; i < count; ++i) {
        const double height =
            400.0 + 600.0 * static_cast<double>(i) / static_cast<double>(count - 1);
        auto baseFromIr =
            randomBaseFromCamera(params, v.rig.baseFromBoard, v.rig.ir, height, random);
        EXPECT_TRUE(baseFromIr.has_value());
        const RigidTransform irFromBoard = baseFromIr->inverse().compose(v.rig.baseFromBoard);
        std::vector<cv::Point2d> corners = projectBoardCorners(params.board, v.rig.ir, irFromBoard);
        for (cv::Point2d& c : corners) {
            c.x += pixelNoise * random.normalish();
            c.y += pixelNoise * random.normalish();
        }
        auto pose = solveBoardPose(corners, params.board, v.rig.ir, "view");
        EXPECT_TRUE(pose.has_value());
        v.irFromBoard.push_back(pose->cameraFromBoard);
        v.baseFromFlange.push_back(
            baseFromIr->compose(v.rig.flangeFromIr.inverse())
                .compose(randomPerturbation(random, flangeNoise_deg, flangeNoise_mm)));
    }
    return v;
}

TEST(HandEyeSolvers, EveryMethodRecoversTheTransformWithoutNoise) {
    const Views v = makeViews(5, 15, 0.0, 0.0, 0.0);
    for (HandEyeMethod m : kAllMethods) {
        auto t = calibrateHandEye(m, v.baseFromFlange, v.irFromBoard, v.rig.baseFromBoard);
        ASSERT_TRUE(t.has_value()) << methodName(m) << ": " << t.error().message();
        // Exact corners and flange poses: what is left is solvePnP's and the solvers' rounding.
        EXPECT_LT(rotationDifference_deg(v.rig.flangeFromIr.rotation, t->rotation), 1e-6)
            << methodName(m);
        EXPECT_LT((v.rig.flangeFromIr.translation_mm - t->translation_mm).norm(), 1e-5)
            << methodName(m);
    }
}

TEST(HandEyeSolvers, StayWithinBoundsUnderTheDefaultNoise) {
    // 0.1 px corner noise (the rendered views' reprojection RMS is about that), and the simulator's
    // default flange error (0.1 mm, 0.02 deg). Bounds for every method at 15 poses: 0.5 deg and
    // 5 mm (Daniilidis, the worst, reaches 3.6 mm on one of these seeds).
    const SimulationParams defaults;
    for (std::uint64_t seed : {1u, 2u, 3u}) {
        const Views v = makeViews(seed, 15, 0.1, defaults.flangeNoise_mm, defaults.flangeNoise_deg);
        for (HandEyeMethod m : kAllMethods) {
            auto t = calibrateHandEye(m, v.baseFromFlange, v.irFromBoard, v.rig.baseFromBoard);
            ASSERT_TRUE(t.has_value()) << methodName(m);
            EXPECT_LT(rotationDifference_deg(v.rig.flangeFromIr.rotation, t->rotation), 0.5)
                << methodName(m);
            EXPECT_LT((v.rig.flangeFromIr.translation_mm - t->translation_mm).norm(), 5.0)
                << methodName(m);
        }
    }
}

TEST(HandEyeSolvers, RefuseTooFewPosesAndTheAverageWithoutTheBoardPose) {
    const Views v = makeViews(7, 3, 0.0, 0.0, 0.0);
    const std::span<const RigidTransform> two(v.baseFromFlange.data(), 2);
    const std::span<const RigidTransform> twoBoards(v.irFromBoard.data(), 2);
    auto few = calibrateHandEye(HandEyeMethod::kTsai, two, twoBoards, std::nullopt);
    ASSERT_FALSE(few.has_value());
    EXPECT_NE(std::string(few.error().message()).find("at least 3"), std::string::npos)
        << few.error().message();
    auto noBoard =
        calibrateHandEye(HandEyeMethod::kAverage, v.baseFromFlange, v.irFromBoard, std::nullopt);
    ASSERT_FALSE(noBoard.has_value());
    EXPECT_NE(std::string(noBoard.error().message()).find("base_from_board"), std::string::npos);
    auto mismatched =
        calibrateHandEye(HandEyeMethod::kPark, v.baseFromFlange, twoBoards, std::nullopt);
    EXPECT_FALSE(mismatched.has_value());
    EXPECT_FALSE(parseMethod("chen").has_value());
    EXPECT_EQ(*parseMethod("daniilidis"), HandEyeMethod::kDaniilidis);
}

}  // namespace
}  // namespace pickline::handeye
