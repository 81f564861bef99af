// Draws ground truth (yellow) and predicted targets (red) over a colour image, as the litchi
// paper's Fig. 11 does: lines with their endpoints, picking points, fruit centres as circles of
// their projected radius, pose arrows, bunch boxes, stem bifurcations, and a small legend.
// 3D items are in the depth camera frame (mm); they reach the colour image through
// calibration.colourFromDepth and the colour camera model. Tool code: may allocate.
#pragma once

#include <Eigen/Core>

#include "algorithms/core/error.hpp"
#include "algorithms/core/image_view.hpp"
#include "drivers/replay/replay_format.hpp"
#include "tools/evaluate/targets_file.hpp"
#include "tools/evaluate/truth.hpp"

namespace pickline {

inline constexpr Rgb8 kTruthColour{255, 255, 0};     // yellow, as in the papers' figures
inline constexpr Rgb8 kPredictedColour{255, 0, 0};   // red

struct OverlayStyle {
    int thickness_px = 2;           // hidden truth (visible_px 0) is drawn 1 px thin
    double poseArrowLength_mm = 0;  // 0: twice the fruit's radius (40 mm without a radius)
    bool legend = true;
    long long frame = -1;           // shown in the legend when >= 0
};

// Depth-camera point (mm) to colour pixel; false behind the colour camera.
class ColourProjector {
public:
    explicit ColourProjector(const Calibration& calibration) : calibration_(calibration) {}
    bool project(const Eigen::Vector3d& p_depth_mm, Eigen::Vector2d& pixel) const;
    // Pixel radius of a sphere of `radius_mm` at `centre_depth_mm` (pinhole scale at its depth).
    double radius_px(const Eigen::Vector3d& centre_depth_mm, double radius_mm) const;

private:
    const Calibration& calibration_;
};

// Either frame pointer may be null (nothing of that kind is drawn). The image is drawn on in
// place; OpenCV failures come back as errors.
Status drawOverlay(ColourView image, const Calibration& calibration, const TruthFrame* truth,
                   const TargetsFrame* predicted, const OverlayStyle& style);

}  // namespace pickline
