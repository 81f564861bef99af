// Which bunch and which bifurcate stem the close shot works on (litchi long/close paper Sec. 2.5
// and Sec. 3.3.3 steps 2-4):
//   bunch       the one whose mask centre is nearest the image centre (Sec. 2.5), or nearest the
//               vertical centre line of the screen (Sec. 3.3.3 step 2). The centre line is the
//               default: the survey's viewpoint puts the camera square in front of the bunch and
//               level with its top, so the bunch sits below the image centre and a neighbour
//               higher up would be nearer the centre point than it; across the line it is not.
//               Ties: the larger mask, then the lower index.
//   forks       the bifurcate stems whose mask centre (rounded to the nearest pixel) lies inside
//               that bunch's mask;
//   main fork   the uppermost of them: the smallest centre y (image y grows downward; ties: the
//               lower index).
// Pure functions of the instances: no memory, no state.
#pragma once

#include <cstdint>
#include <span>

#include "algorithms/segmentation/instances.hpp"

namespace pickline::pipelines {

enum class CentreRule : std::uint8_t {
    kCentreLine,   // |x - cx|: the vertical centre line of the screen (Sec. 3.3.3)
    kImageCentre,  // distance to (cx, cy) (Sec. 2.5)
};

// Index of the chosen bunch, or -1 when there is none. cx, cy: the image centre, pixels.
int centreBunch(std::span<const segmentation::InstanceMask> bunches, float cx_px, float cy_px,
                CentreRule rule) noexcept;

struct ForkChoice {
    int fork = -1;             // index of the main bifurcate stem, -1: none inside the bunch
    std::uint32_t inside = 0;  // bifurcate stems whose centre lies in the bunch
};

ForkChoice mainFork(const segmentation::InstanceMask& bunch,
                    std::span<const segmentation::InstanceMask> forks) noexcept;

}  // namespace pickline::pipelines
