// The positioning line of the fruit-bearing stem (litchi long/close paper Sec. 2.5, Sec. 3.3.3
// steps 5-6, Fig. 9 "Point + Line"): the stem mask thinned by Zhang-Suen (skeleton/zhang_suen.hpp,
// as the paper), burrs removed (skeleton/burr_removal.hpp), pruned at branch points to one path
// (skeleton/branch_pruning.hpp: what thinning leaves of a lumpy mask's sides goes), every path
// pixel lifted to 3D at the reference depth, and the PCA line of those points
// (fitting/pca_line.hpp).
//
// Why the reference depth for every pixel, not each pixel's own: the paper's point. The stem is a
// few millimetres thick and structured-light or ToF depth on it is unreliable ("prone to returning
// wrong results when acquiring depth information of fine objects"), while the main bifurcate stem
// below it is large and its depth is sound; the line is set at that depth, so a few wrong stem
// depths cannot tilt or shift it. The line therefore lies in the plane z = reference depth of the
// colour camera: its image position is exact, its tilt toward the camera is not measured (the
// paper's "too long or too short" cases, harmless for the cut since the depth is the fork's).
//
// Output, colour camera frame, as every picking line: p0 = the lower end, p1 = the top end of the
// line (smallest image y) = the picking point (Sec. 3.3.3: "the top point of the positioning line
// was chosen as the actual picking point", so the cutter stays clear of the fork), direction
// p0 -> p1 (up), confidence = the
// first component's contribution ratio, support = path pixels; and the two ends in image pixels.
// configure() carves every buffer; process() never allocates.
#pragma once

#include <cstdint>
#include <span>

#include <Eigen/Core>

#include "algorithms/core/arena.hpp"
#include "algorithms/core/camera_model.hpp"
#include "algorithms/core/error.hpp"
#include "algorithms/core/image_view.hpp"
#include "algorithms/core/point_cloud.hpp"
#include "algorithms/core/targets.hpp"
#include "algorithms/fitting/pca_line.hpp"
#include "algorithms/skeleton/branch_pruning.hpp"
#include "algorithms/skeleton/burr_removal.hpp"
#include "algorithms/skeleton/zhang_suen.hpp"

namespace pickline::pipelines {

struct StemLineParams {
    skeleton::ZhangSuenParams thinning;
    // Spurs shorter than this are burrs. Thinning a stem 20-40 px wide at close range leaves spurs
    // of about half its width at the ends and on bumps; pipeline choice (the litchi paper's 10 px
    // is for 1-3 px twigs).
    skeleton::BurrRemovalParams burrs{.maxSpurLength = 24};
    skeleton::BranchPruningParams pruning;
    bool prune = true;
    // A line needs this many path pixels (and points spread along it).
    std::uint32_t minSupport = 10;
    std::uint32_t maxPathPixels =
        16384;  // points lifted; more are counted, the line uses the first
};

struct StemLineStats {
    bool tooLarge = false;             // the stem's box exceeds the configured size: no line
    std::uint32_t skeletonPixels = 0;  // after burr removal and pruning
    std::uint32_t overflow = 0;        // path pixels beyond maxPathPixels
    bool fitted = false;               // false: too few pixels or no spread
};

// The line in the colour image, pixels.
struct StemLine2d {
    Eigen::Vector2f top_px = Eigen::Vector2f::Zero();
    Eigen::Vector2f bottom_px = Eigen::Vector2f::Zero();
};

class StemLine {
public:
    Status configure(const StemLineParams& params, int maxWidth, int maxHeight,
                     Arena& arena) noexcept;

    // maxWidth x maxHeight: the largest stem box it takes (the buffers of thinning, burr removal
    // and pruning are sized by it); a larger one gives stats.tooLarge and no line.
    // stem: 0/1 mask whose (0, 0) is colour pixel (x0, y0); colour: the colour camera; z_mm: the
    // reference depth along the colour camera's z. Writes `line` (colour camera frame, see above)
    // and `image` when stats.fitted.
    Expected<StemLineStats> process(ConstLabelView stem, int x0, int y0, const CameraModel& colour,
                                    float z_mm, PickingLine& line, StemLine2d& image) noexcept {
        return process(stem, x0, y0, colour, z_mm, 0.0f, 0.0f, line, image);
    }
    // A stem leaning towards or away from the camera: the path pixel on colour row v is lifted at
    // z_mm + zPerRow_mm * (v - refRow) instead (pixels where that is not positive are skipped).
    Expected<StemLineStats> process(ConstLabelView stem, int x0, int y0, const CameraModel& colour,
                                    float z_mm, float zPerRow_mm, float refRow, PickingLine& line,
                                    StemLine2d& image) noexcept;

    // The path of the last process(), over the stem mask's box (0/1).
    ConstLabelView skeleton() const noexcept { return skeleton_; }

private:
    StemLineParams params_{};
    int maxWidth_ = 0, maxHeight_ = 0;
    skeleton::ZhangSuenThinning thinning_;
    skeleton::BurrRemoval burrs_;
    skeleton::BranchPruning pruning_;
    fitting::PcaLineFitter pca_;
    std::span<std::uint8_t> storage_;
    LabelView skeleton_;
    PointCloud points_;
    std::span<std::int32_t> zeros_;  // every point in cluster 0
};

}  // namespace pickline::pipelines
