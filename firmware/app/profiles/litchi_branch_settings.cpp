#include "firmware/app/profiles/litchi_branch_settings.hpp"

namespace pickline {

namespace {

using S = LitchiBranchSettings;

constexpr EnumName kCoreRules[] = {
    {"greater_than", static_cast<int>(clustering::CoreRule::kGreaterThan)},
    {"at_least", static_cast<int>(clustering::CoreRule::kAtLeast)},
};
constexpr EnumName kScanOrders[] = {
    {"column_major", static_cast<int>(skeleton::PruningScanOrder::kColumnMajor)},
    {"row_major", static_cast<int>(skeleton::PruningScanOrder::kRowMajor)},
};

constexpr EnumName kGeometries[] = {
    {"colour_grid", static_cast<int>(pipelines::LitchiBranchGeometry::kColourGrid)},
    {"depth_aligned", static_cast<int>(pipelines::LitchiBranchGeometry::kDepthAligned)},
};

constexpr KeySpec kKeys[] = {
    enumKey<&S::geometry>("geometry", kGeometries,
                          "image stages on the reduced colour label map, or on the depth-aligned map",
                          "depth_aligned is the litchi paper's Sec. II-B; colour_grid keeps thin twigs whole"),
    numberKey<&S::gridScale>("grid_scale", 1, 8, "px",
                             "colour_grid: colour pixels per grid cell side (the label map is reduced by it)",
                             "pipeline choice: 2 keeps 2-6 mm twigs whole at 1.2 m; 3 or 4 are faster and lose recall"),
    boolKey<&S::removeThickBranches>("remove_thick_branches",
                                     "colour_grid: remove main branches (wider than a twig in mm) first",
                                     "main branches share the twig label and would win the pruning"),
    numberKey<&S::thickCoreHalfWidth_mm>("thick_core_half_width_mm", 0.5, 100, "mm",
                                         "colour_grid: half-width from which a twig pixel is a main branch",
                                         "pipeline choice: fruit-bearing twigs are at most 6 mm thick, main branches 18 mm"),
    boolKey<&S::pointsAlongTwig>("points_along_twig",
                                 "colour_grid: skeleton depth fitted along each path; false: nearest depth sample per cell",
                                 "pipeline choice: ToF depth drops out on thin twigs"),
    numberKey<&S::pointSpacing_mm>("point_spacing_mm", 0.5, 50, "mm",
                                   "points_along_twig: path length per 3D skeleton point",
                                   "about one grid cell at the far end of the working range"),
    numberKey<&S::depthOutlier_mm>("depth_outlier_mm", 1, 500, "mm",
                                   "points_along_twig: a depth seed this far from the path's depth fit is dropped",
                                   "a twig's depth varies by a few mm; leaves and fruit behind it by more"),
    numberKey<&S::minPathLength_mm>("min_path_length_mm", 0, 1000, "mm",
                                    "points_along_twig: skeleton regions shorter than this give no points (0 keeps all)",
                                    "pipeline choice: the stalk pieces fruits cut off around a bunch"),
    numberKey<&S::fruitSeedRadius_cells>("fruit_seed_radius_cells", 0, 6, "cells",
                                         "points_along_twig: a path without depth on twig takes seeds from fruit within this radius (0: none)",
                                         "pipeline choice: the bunch a twig bears is where ToF depth survives"),
    numberKey<&S::fruitWindow_px>("fruit_window_px", 0, 31, "px",
                                  "side of the window searched for fruit around a twig pixel (odd); 0: per geometry",
                                  "litchi paper Sec. II-B-2 step (2): 7x7"),
    numberKey<&S::holeFillConnectivity>("hole_fill_connectivity", 4, 8, "",
                                        "4 or 8: paths to the border in the grey-image hole fill",
                                        "MATLAB imfill 2-D default (paper ref. [45])"),
    numberKey<&S::maxSpurLength_px>("max_spur_length_px", 0, 1000, "px",
                                    "skeleton spurs shorter than this are burrs and removed; 0: per geometry",
                                    "about three twig widths at 1 m on a Kinect V2"),
    numberKey<&S::burrRounds>("burr_rounds", 1, 100, "", "rounds of spur removal",
                              "spurs exposed by a removal go in the next round"),
    numberKey<&S::minComponentLength_px>("min_component_length_px", 0, 10000, "px",
                                         "isolated skeleton paths shorter than this are removed (0 keeps all)",
                                         "pipeline choice"),
    enumKey<&S::coreRule>("core_rule", kCoreRules,
                          "DBSCAN core object: neighbours greater than MinPts, or at least MinPts",
                          "litchi paper Sec. II-B-3: greater than"),
    numberKey<&S::maxK>("max_k", 2, 1000, "", "largest K of the K-ANN Eps list",
                        "the paper's stable run ends at K = 52"),
    numberKey<&S::stableRunLength>("stable_run_length", 2, 100, "",
                                   "consecutive K with the same cluster count that make it stable",
                                   "litchi paper Sec. II-B-3: five times in a row"),
    numberKey<&S::knnCell_mm>("knn_cell_mm", 1, 1000, "mm", "cell of the k-NN grid (speed only)",
                              "about the K-th neighbour distance at mid K"),
    numberKey<&S::maxSkeletonPoints>("max_skeleton_points", 16, 1000000, "points",
                                     "3D skeleton points a frame may hold; more are dropped and reported",
                                     "paper: about 800 per image in 70 % of images"),
    numberKey<&S::minLineSupport>("min_line_support", 2, 100000, "points",
                                  "clusters with fewer points get no picking line", "pipeline choice"),
    numberKey<&S::pickingOffset_mm>("picking_offset_mm", 0, 500, "mm",
                                    "picking point: this far from the upper end toward the bunch",
                                    "litchi paper: the cut goes at the upper end"),
    numberKey<&S::minLineContribution>("min_line_contribution", 0, 1, "",
                                       "lines whose first PCA component explains less of the variance are dropped (0 keeps all)",
                                       "litchi paper Sec. II-B-4: 78.66 % on average; a straight twig is near 1"),
    numberKey<&S::minLineLength_mm>("min_line_length_mm", 0, 1000, "mm",
                                    "lines shorter than this in 3D are dropped (0 keeps all)",
                                    "pipeline choice: short lines are stalk pieces"),
    numberKey<&S::maxLineLength_mm>("max_line_length_mm", 0, 5000, "mm",
                                    "lines longer than this in 3D are dropped (0: no limit)",
                                    "pipeline choice: a cluster that spans two branches is long"),
    numberKey<&S::fruitAtLowerEnd_mm>("fruit_at_lower_end_mm", 0, 500, "mm",
                                      "a line is kept only with a fruit depth sample this near its lower end in 3D (0: no check)",
                                      "measured on generated scenes: the bunch hangs at the lower end; a line with wrong depth has none"),
    numberKey<&S::minFruitSamples>("min_fruit_samples", 1, 10000, "samples",
                                   "fruit_at_lower_end_mm: fruit depth samples needed within that distance",
                                   "measured on generated scenes: a fruit's rim can hold a sample of what lies behind it"),
    enumKey<&S::pruningOrder>("pruning_order", kScanOrders, "order in which branch points are pruned",
                              "litchi paper Sec. II-B-2: by row, then by column (MATLAB order)"),
};

constexpr SectionSpec kSection =
    sectionOf<S>("litchi_branch", "litchi fruit-bearing branch pipeline (litchi paper Sec. II-B)", kKeys);

}  // namespace

const SectionSpec& litchiBranchSection() { return kSection; }

pipelines::LitchiBranchParams litchiBranchParams(const Config& config, const LitchiBranchSettings& s) {
    pipelines::LitchiBranchParams p;
    p.geometry = s.geometry;
    p.grid.scale = s.gridScale;
    p.removeThickBranches = s.removeThickBranches;
    p.thickBranches.coreHalfWidth_mm = static_cast<float>(s.thickCoreHalfWidth_mm);
    p.pointsAlongTwig = s.pointsAlongTwig;
    p.skeletonPoints.spacing_mm = static_cast<float>(s.pointSpacing_mm);
    p.skeletonPoints.outlier_mm = static_cast<float>(s.depthOutlier_mm);
    p.skeletonPoints.minPathLength_mm = static_cast<float>(s.minPathLength_mm);
    p.skeletonPoints.fruitRadius = s.fruitSeedRadius_cells;
    p.registration.minDepth_mm = config.registration.minDepth_mm;
    p.registration.maxDepth_mm = config.registration.maxDepth_mm;
    p.holeFill.connectivity = s.holeFillConnectivity;
    p.fruitlessTwigs.windowSize = s.fruitWindow_px;
    p.burrs.maxSpurLength = s.maxSpurLength_px;
    p.burrs.maxRounds = s.burrRounds;
    p.burrs.minComponentLength = s.minComponentLength_px;
    p.pruning.scanOrder = s.pruningOrder;
    p.clustering.maxK = s.maxK;
    p.clustering.stableRunLength = s.stableRunLength;
    p.clustering.core.rule = s.coreRule;
    p.clustering.knnCellSize_mm = static_cast<float>(s.knnCell_mm);
    p.clustering.maxPoints = s.maxSkeletonPoints;
    p.lines.minSupport = s.minLineSupport;
    p.lines.pickingOffset_mm = static_cast<float>(s.pickingOffset_mm);
    p.acceptance.minContribution = static_cast<float>(s.minLineContribution);
    p.acceptance.minLength_mm = static_cast<float>(s.minLineLength_mm);
    p.acceptance.maxLength_mm = static_cast<float>(s.maxLineLength_mm);
    p.acceptance.fruitRadius_mm = static_cast<float>(s.fruitAtLowerEnd_mm);
    p.acceptance.minFruitSamples = s.minFruitSamples;
    p.lines.maxClusters = static_cast<std::size_t>(config.limits.maxClusters) > 0
                              ? static_cast<std::size_t>(config.limits.maxClusters)
                              : 64;
    return p;
}

}  // namespace pickline
