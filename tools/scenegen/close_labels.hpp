// Labels and instances of the litchi close view (REPLAY-FORMAT.md classes 4 and 5), drawn from the
// rendered object map the way the litchi long/close paper labelled its close shots (Sec. 3.3.1):
//
// - bunch (4): every pixel showing one of a bunch's fruits, its fruit-bearing stem, bifurcate stems,
//   stalks or pedicels, and every pixel of a hole in that region ("the area had to be without
//   holes"), unless the hole shows another bunch. Instance: the bunch's id.
// - bifurcate stem (5), drawn over the bunch: per fork, a quadrilateral in the colour image — a
//   rectangle along the parent stem's image direction at the junction, reaching up the parent
//   twice as far as down the daughters, so the bifurcated part takes one third of its area and the
//   unbifurcated part two thirds (the paper's "area ratio of the bifurcated part to the
//   unbifurcated part at ~1/2"); as wide as the daughters' spread over that reach plus their
//   thickness and 1 px. Pixels inside it that show something more than the parent radius + 5 mm in
//   front of the junction (a leaf, a fruit) are left as they are. A fork is labelled only when its
//   junction pixel shows its stem and the rectangle reaches at least kMinForkReach_px up the
//   parent (the paper left individuals too small to label unlabelled). Lower forks are drawn
//   first, so the main fork of the centre bunch is complete where rectangles overlap.
//   Instance: the fork's id. Where a rectangle closes a gap between two stems, the enclosed
//   pixels become the bunch's, so the whole mask (below) stays hole-free.
//
// A bunch's whole mask, as the paper labels it, is therefore its label-4 pixels together with the
// label-5 pixels of its forks.
#pragma once

#include <cstdint>
#include <vector>

#include "algorithms/core/camera_model.hpp"
#include "tools/scenegen/scene.hpp"
#include "tools/scenegen/vec3.hpp"

namespace pickline::scenegen {

inline constexpr double kMinForkReach_px = 4.0;
inline constexpr double kForkOccluderMargin_mm = 5.0;

// A fork's labelled rectangle in the colour image (pixel centres at integers).
struct ForkQuad {
    bool valid = false;           // the fork projects in front of the camera with a direction
    double ju = 0.0, jv = 0.0;    // the junction
    double au = 0.0, av = 0.0;    // unit image direction up the parent stem
    double up_px = 0.0;           // reach up the parent
    double down_px = 0.0;         // reach down the daughters: up_px / 2
    double halfWidth_px = 0.0;
    double junctionZ_mm = 0.0;    // colour-camera z of the junction
};

ForkQuad forkQuad(const SceneObject& fork, const CameraModel& colour, const Pose& colourFromDepth);
bool insideForkQuad(const ForkQuad& q, double u, double v) noexcept;

// Rewrites `labels` and `instances` (colour resolution) of a close-view frame. `objects` is the
// object each colour pixel shows (the ray caster's), `colourZ_mm` its colour-camera z.
void labelCloseView(const Scene& scene, const CameraModel& colour, const Pose& colourFromDepth,
                    const std::vector<std::uint16_t>& objects, const std::vector<float>& colourZ_mm,
                    std::vector<std::uint8_t>& labels, std::vector<std::uint16_t>& instances);

}  // namespace pickline::scenegen
