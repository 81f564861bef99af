// The litchi fruit-bearing branch pipeline (litchi paper, Sec. II-B), from the colour label map
// and the depth image to one 3D picking line per fruit-bearing branch:
//
//   registration      depth -> colour labels, XYZ per depth pixel, working range (eq. 1-2)
//   hole_fill         the paper's grey-image hole fill of the aligned label map
//   fruitless_twigs   twig regions without fruit in a 7x7 neighbourhood removed
//   thinning          Zhang-Suen to one-pixel twigs
//   burrs             spur removal
//   pruning           SUM / FLAG / RTO pruning at branch points (Fig. 6-7)
//   points            3D points of the pruned skeleton (eq. 3)
//   clustering        revised DBSCAN with adaptive Eps / MinPts (Sec. II-B-3)
//   lines             one PCA line per cluster (Sec. II-B-4)
//   acceptance        lines that do not look like one fruit-bearing branch dropped
//                     (line_acceptance.hpp: contribution ratio, 3D length, fruit at the lower end)
//
// Two geometries for the image stages (LitchiBranchParams::geometry):
//
//  kColourGrid (default)  the stages run on the colour label map reduced by an integer scale
//      (registration/colour_grid_registration.hpp), where 2-6 mm twigs are whole; before the
//      fruitless-twig rule, thick main branches are removed by local width in mm
//      (morphology/thick_branch_removal.hpp), so that each fruit-bearing twig is a region of its
//      own; the skeleton's 3D points come from registration/skeleton_points.hpp, which carries the
//      depth of the samples that landed on twig along each skeleton path to the cells without one
//      (pointsAlongTwig; off: each skeleton pixel takes the nearest depth sample that landed on
//      twig within pointRadius cells, each depth sample used once). Hole filling is off here
//      (holeFillOnGrid): the paper fills the holes that depth drop-outs punch into its aligned
//      map, and the colour label map has none.
//  kDepthAligned (the paper)  every stage on the aligned label map at depth resolution (eq. 1),
//      as Sec. II-B describes. On a Kinect V2 a fruit-bearing twig is 0.7-2 depth pixels wide and
//      ToF depth drops out on it, so it comes out broken or missing, and a twig that joins a main
//      branch is pruned away in favour of the main branch: measured on generated scenes this
//      geometry finds few fruit-bearing branches (see the README of this folder).
//
// configure() carves every buffer; process() never allocates.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "algorithms/clustering/adaptive_dbscan.hpp"
#include "algorithms/core/arena.hpp"
#include "algorithms/core/camera_model.hpp"
#include "algorithms/core/error.hpp"
#include "algorithms/core/image_view.hpp"
#include "algorithms/core/point_cloud.hpp"
#include "algorithms/core/rigid_transform.hpp"
#include "algorithms/core/targets.hpp"
#include "algorithms/fitting/pca_line.hpp"
#include "algorithms/morphology/fruitless_twig_filter.hpp"
#include "algorithms/morphology/hole_fill.hpp"
#include "algorithms/morphology/thick_branch_removal.hpp"
#include "algorithms/pipelines/litchi_branch/line_acceptance.hpp"
#include "algorithms/pipelines/stage_hooks.hpp"
#include "algorithms/registration/colour_grid_registration.hpp"
#include "algorithms/registration/depth_registration.hpp"
#include "algorithms/registration/mask_points.hpp"
#include "algorithms/registration/skeleton_points.hpp"
#include "algorithms/skeleton/branch_pruning.hpp"
#include "algorithms/skeleton/burr_removal.hpp"
#include "algorithms/skeleton/zhang_suen.hpp"

namespace pickline::pipelines {

enum class LitchiBranchGeometry : std::uint8_t {
    kColourGrid,     // image stages on the reduced colour label map (see above)
    kDepthAligned,   // litchi paper Sec. II-B: image stages on the aligned depth-resolution map
};

struct LitchiBranchParams {
    LitchiBranchGeometry geometry = LitchiBranchGeometry::kColourGrid;
    registration::RegistrationParams registration;
    registration::ColourGridParams grid;          // kColourGrid only
    bool holeFillOnGrid = false;                  // kColourGrid: no depth holes to fill
    bool removeThickBranches = true;              // kColourGrid; pipeline choice, see above
    morphology::ThickBranchParams thickBranches;
    // Cells searched around a skeleton pixel for a depth sample on twig, and around a thick-branch
    // candidate for its depth. 3 cells at scale 2 is about one depth pixel's footprint (2.9 colour
    // pixels) plus the misregistration of the calibration.
    int pointRadius = 3;
    // kColourGrid: depth carried along each skeleton path (registration/skeleton_points.hpp); its
    // searchRadius is pointRadius. Pipeline choice (the paper takes depth where it lands).
    // minPathLength_mm 30: measured on generated scenes, it leaves out the stalk fragments around
    // a bunch (precision 0.50 -> 0.62 on seed 9001, recall unchanged; see the README).
    bool pointsAlongTwig = true;
    registration::SkeletonPointsParams skeletonPoints{.minPathLength_mm = 30.0f};
    morphology::HoleFillParams holeFill;
    // litchi paper Sec. II-B-2: 7x7 at depth resolution. Set per geometry at configure() when left
    // at 0: 7 for kDepthAligned, 7 depth pixels' extent in cells for kColourGrid.
    morphology::FruitlessTwigParams fruitlessTwigs{.windowSize = 0};
    skeleton::ZhangSuenParams thinning;
    // maxSpurLength 0: the burr stage's default (10 px at depth resolution), scaled to cells for
    // kColourGrid.
    skeleton::BurrRemovalParams burrs{.maxSpurLength = 0};
    skeleton::BranchPruningParams pruning;
    clustering::AdaptiveDbscanParams clustering;  // its maxPoints is the skeleton point capacity
    fitting::PcaLineParams lines;
    // Defaults chosen on generated tuning scenes (seeds 9101, 9102; README of this folder): a
    // fruit-bearing branch ends at its bunch (10 fruit depth samples within 40 mm of the lower
    // end); generated fruit-bearing branches are 30-200 mm long; 0.8 is about the paper's average
    // contribution ratio (78.66 %).
    LineAcceptanceParams acceptance{.minContribution = 0.8f,
                                    .minLength_mm = 30.0f,
                                    .maxLength_mm = 250.0f,
                                    .fruitRadius_mm = 40.0f,
                                    .minFruitSamples = 10};
};

// What the frame went through, for the console line, the profiler and tuning.
struct LitchiBranchReport {
    registration::RegistrationStats registration;
    registration::ColourGridStats grid;        // kColourGrid
    std::uint32_t thickPixelsRemoved = 0;      // kColourGrid
    std::uint32_t holePixelsFilled = 0;
    std::uint32_t twigRegions = 0;
    std::uint32_t twigRegionsKept = 0;
    std::uint32_t skeletonPixels = 0;     // after pruning
    registration::MaskPointsStats points;
    registration::SkeletonPointsStats skeletonPoints;  // kColourGrid with pointsAlongTwig
    clustering::AdaptiveDbscanResult clustering;
    fitting::PcaLineStats lines;          // lines.fitted: the lines handed on, after acceptance
    LineAcceptanceStats acceptance;       // the PCA lines acceptance dropped, by reason
    bool partial = false;                 // a capacity was reached: some points or lines dropped
};

class LitchiBranchPipeline {
public:
    Status configure(const LitchiBranchParams& params, const CameraModel& depthCamera,
                     const CameraModel& colourCamera, const RigidTransform& colourFromDepth,
                     Arena& arena) noexcept;

    // depth: the depth camera's image; colourLabels: classes per colour pixel (labels.hpp).
    // Lines go to lines[0 .. report.lines.fitted); the rest of `lines` is untouched.
    Expected<LitchiBranchReport> process(ConstDepthView depth, ConstLabelView colourLabels,
                                         std::span<PickingLine> lines,
                                         const StageHooks& hooks = {}) noexcept;

    // Intermediate results of the last process() (this object's memory): alignedLabels at depth
    // resolution (kDepthAligned only; all background for kColourGrid, which does not gather it);
    // the others at the geometry's resolution (gridLabels: kColourGrid only).
    ConstLabelView alignedLabels() const noexcept { return registration_.alignedLabels(); }
    ConstLabelView gridLabels() const noexcept { return grid_.labels(); }
    ConstLabelView filledLabels() const noexcept { return filled_; }
    ConstLabelView skeleton() const noexcept { return mask_; }
    const PointCloud& skeletonPoints() const noexcept { return cloud_; }
    std::span<const std::int32_t> clusterLabels() const noexcept { return clusterLabels_; }

private:
    Status configureImageStages(const LitchiBranchParams& params, int w, int h, Arena& arena) noexcept;
    Expected<registration::MaskPointsStats> gridPoints() noexcept;
    static float gridDepthAt(const void* context, int x, int y) noexcept;

    LitchiBranchGeometry geometry_ = LitchiBranchGeometry::kColourGrid;
    bool holeFillOnGrid_ = false;
    bool removeThick_ = true;
    bool pointsAlongTwig_ = true;
    registration::SkeletonPoints skeletonPoints_;
    int pointRadius_ = 3;
    registration::DepthRegistration registration_;
    registration::ColourGridRegistration grid_;
    morphology::ThickBranchRemoval thick_;
    std::span<std::uint32_t> sampleStamp_;  // per depth pixel: frame stamp when used as a point
    std::uint32_t stamp_ = 0;
    morphology::HoleFill holeFill_;
    morphology::FruitlessTwigFilter fruitlessTwigs_;
    skeleton::ZhangSuenThinning thinning_;
    skeleton::BurrRemoval burrs_;
    skeleton::BranchPruning pruning_;
    clustering::AdaptiveDbscan clustering_;
    fitting::PcaLineFitter lines_;
    LineAcceptance acceptance_;
    LabelView filled_;
    LabelView mask_;
    PointCloud cloud_;
    std::span<std::int32_t> clusterLabels_;
};

}  // namespace pickline::pipelines
