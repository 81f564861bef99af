// Acceptance of the PCA picking lines (after litchi paper Sec. II-B-4): a line is handed on only
// when it looks like one fruit-bearing branch. Measured on generated scenes (README of this folder),
// most false lines are clusters whose depth came from what lies behind or in front of a thin twig
// (ToF drop-outs and mixed pixels), clusters that join two branches, and pieces of fruitless twigs;
// a fruit-bearing branch ends at its bunch, so the check that tells them apart best is a fruit
// depth sample close to the line's lower end in 3D.
//
//   minContribution  the first component's contribution ratio l1 / (l1 + l2 + l3) at least this
//                    (the paper averages 78.66 % over its lines); 0 accepts any
//   minLength_mm     |p1 - p0| at least this; 0 accepts any
//   maxLength_mm     |p1 - p0| at most this; 0: no limit (clusters spanning two branches are long)
//   fruitRadius_mm   minFruitSamples depth samples on fruit within this 3D distance of the lower
//                    end p0; 0: off. More than one sample, because the cells at a fruit's rim can
//                    hold a sample of what lies behind it (ToF mixed pixels).
//
// The fruit samples are a label map of cells (the colour grid or the depth-aligned map) with the
// depth sample each cell holds; a line's lower end is projected into it through the cells' pinhole
// (the colour camera at 1 / scale, or the depth camera), and the cells within the radius' image
// extent are read (at most maxWindowCells from the centre, a bound on the time per line).
// Lines are kept in order, compacted to the front of the span. configure() only checks and
// stores; process() never allocates.
#pragma once

#include <cstdint>
#include <span>

#include "algorithms/core/camera_model.hpp"
#include "algorithms/core/error.hpp"
#include "algorithms/core/image_view.hpp"
#include "algorithms/core/rigid_transform.hpp"
#include "algorithms/core/targets.hpp"
#include "algorithms/registration/colour_grid_registration.hpp"
#include "algorithms/registration/xyz_planes.hpp"

namespace pickline::pipelines {

struct LineAcceptanceParams {
    float minContribution = 0.0f;
    float minLength_mm = 0.0f;
    float maxLength_mm = 0.0f;
    float fruitRadius_mm = 0.0f;
    int minFruitSamples = 1;
    int maxWindowCells = 48;  // half-side of the searched window, cells; speed bound only
};

struct LineAcceptanceStats {
    std::uint32_t accepted = 0;
    std::uint32_t lowContribution = 0;
    std::uint32_t tooShort = 0;
    std::uint32_t tooLong = 0;
    std::uint32_t noFruitAtLowerEnd = 0;
};

// Where the fruit depth samples are: `labels` holds a class per cell; the depth sample of a cell
// is grid->sampleInCell(cell), or, without a grid, the cell index itself (a map at depth
// resolution); its XYZ (depth camera frame, mm) is in `xyz`.
struct FruitSamples {
    ConstLabelView labels;
    const registration::ColourGridRegistration* grid = nullptr;
    registration::XyzPlanes xyz;
};

class LineAcceptance {
public:
    // cellCamera: the camera whose pixels, divided by `scale`, are the cells of the label map;
    // cellFromDepth maps depth-frame points into that camera's frame.
    Status configure(const LineAcceptanceParams& params, const Intrinsics& cellCamera,
                     const RigidTransform& cellFromDepth, int scale) noexcept;

    // Keeps the accepted lines of lines[0 .. count) at the front, in order; stats.accepted of them.
    Expected<LineAcceptanceStats> process(std::span<PickingLine> lines, std::uint32_t count,
                                          const FruitSamples& fruit) const noexcept;

    // Whether minFruitSamples fruit samples lie within fruitRadius_mm of p_mm (depth frame);
    // exposed for tests.
    bool fruitNear(const Eigen::Vector3f& p_mm, const FruitSamples& fruit) const noexcept;

private:
    LineAcceptanceParams params_{};
    float fx_ = 0.0f, fy_ = 0.0f, cx_ = 0.0f, cy_ = 0.0f;  // of the camera, in its pixels
    float r_[9] = {};
    float t_[3] = {};
    int scale_ = 1;
    bool configured_ = false;
};

}  // namespace pickline::pipelines
