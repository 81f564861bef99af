// The litchi long-close paper's hand-eye error (Sec. 3.1, eq. 6-7, Table 1): every board corner
// seen by the colour camera, with its depth, is carried into the robot base,
//   p_base_ij = base_from_flange_i * flange_from_ir * ir_from_colour * p_colour_ij      (eq. 6)
// and, per capturing distance, the error of corner j is the mean distance of its samples from
// their mean, d_j = 1/N sum_i |p_base_ij - mean_i p_base_ij|                              (eq. 7);
// Table 1 gives the mean, maximum and standard deviation of d_j over the corners.
#pragma once

#include <span>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "algorithms/core/camera_model.hpp"
#include "algorithms/core/error.hpp"
#include "algorithms/core/rigid_transform.hpp"
#include "tools/handeye/checker_board.hpp"

namespace pickline::handeye {

// One check view measured: each corner's colour-frame point (mm) from its pixel and depth.
struct CheckObservation {
    double band_mm = 0.0;
    RigidTransform baseFromFlange;
    std::vector<Eigen::Vector3d> cornersColour_mm;
    std::vector<bool> hasDepth;  // false: no valid depth around the corner
    double reprojectionRms_px = 0.0;
};

// Corners of `grey` (board_detection.hpp) and their depth: the median of the valid depth samples in
// a `depthWindow` x `depthWindow` window around the corner's pixel (1: that pixel alone, as the
// paper's single depth read), times the camera's depth unit.
Expected<CheckObservation> measureCheckView(const cv::Mat& grey, const cv::Mat& depth,
                                            const CheckerBoard& board, const CameraModel& colour,
                                            int depthWindow, const std::string& what);

struct BandError {
    double band_mm = 0.0;
    int views = 0;
    int corners = 0;  // corners with a d_j (seen with depth in at least two views)
    double mean_mm = 0.0;
    double max_mm = 0.0;
    double std_mm = 0.0;              // population standard deviation of d_j
    double reprojectionRms_px = 0.0;  // mean over the band's views
};

// Table 1 rows for every band present, in the order of first appearance.
std::vector<BandError> cornerErrorByBand(std::span<const CheckObservation> views, int cornerCount,
                                         const RigidTransform& flangeFromIr,
                                         const RigidTransform& irFromColour);

// The paper's Table 1, for the report.
struct PaperBand {
    double band_mm;
    double max_mm;
    double std_mm;
    double mean_mm;
};
inline constexpr PaperBand kPaperTable1[] = {
    {400.0, 2.44, 0.13, 2.15},  {500.0, 2.78, 0.16, 2.43}, {600.0, 3.92, 0.27, 2.86},
    {700.0, 3.82, 0.32, 2.98},  {800.0, 4.48, 0.36, 3.50}, {900.0, 5.07, 0.42, 4.26},
    {1000.0, 5.95, 0.55, 4.48},
};
const PaperBand* paperBand(double band_mm) noexcept;  // null for a distance the paper did not test

}  // namespace pickline::handeye
