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
//
// All image stages run at depth resolution on the aligned label map. configure() carves every
// buffer; process() never allocates.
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
#include "algorithms/pipelines/stage_hooks.hpp"
#include "algorithms/registration/depth_registration.hpp"
#include "algorithms/registration/mask_points.hpp"
#include "algorithms/skeleton/branch_pruning.hpp"
#include "algorithms/skeleton/burr_removal.hpp"
#include "algorithms/skeleton/zhang_suen.hpp"

namespace pickline::pipelines {

struct LitchiBranchParams {
    registration::RegistrationParams registration;
    morphology::HoleFillParams holeFill;
    morphology::FruitlessTwigParams fruitlessTwigs;
    skeleton::ZhangSuenParams thinning;
    skeleton::BurrRemovalParams burrs;
    skeleton::BranchPruningParams pruning;
    clustering::AdaptiveDbscanParams clustering;  // its maxPoints is the skeleton point capacity
    fitting::PcaLineParams lines;
};

// What the frame went through, for the console line, the profiler and tuning.
struct LitchiBranchReport {
    registration::RegistrationStats registration;
    std::uint32_t holePixelsFilled = 0;
    std::uint32_t twigRegions = 0;
    std::uint32_t twigRegionsKept = 0;
    std::uint32_t skeletonPixels = 0;     // after pruning
    registration::MaskPointsStats points;
    clustering::AdaptiveDbscanResult clustering;
    fitting::PcaLineStats lines;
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

    // Intermediate results of the last process(), at depth resolution (this object's memory).
    ConstLabelView alignedLabels() const noexcept { return registration_.alignedLabels(); }
    ConstLabelView filledLabels() const noexcept { return filled_; }
    ConstLabelView skeleton() const noexcept { return mask_; }
    const PointCloud& skeletonPoints() const noexcept { return cloud_; }
    std::span<const std::int32_t> clusterLabels() const noexcept { return clusterLabels_; }

private:
    registration::DepthRegistration registration_;
    morphology::HoleFill holeFill_;
    morphology::FruitlessTwigFilter fruitlessTwigs_;
    skeleton::ZhangSuenThinning thinning_;
    skeleton::BurrRemoval burrs_;
    skeleton::BranchPruning pruning_;
    clustering::AdaptiveDbscan clustering_;
    fitting::PcaLineFitter lines_;
    LabelView filled_;
    LabelView mask_;
    PointCloud cloud_;
    std::span<std::int32_t> clusterLabels_;
};

}  // namespace pickline::pipelines
