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
    boolKey<&S::removeThickBranches>("remove_thick_branches",
                                     "colour_grid: remove main branches (wider than a twig in mm) first",
                                     "main branches share the twig label and would win the pruning"),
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
    p.removeThickBranches = s.removeThickBranches;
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
    p.lines.maxClusters = static_cast<std::size_t>(config.limits.maxClusters) > 0
                              ? static_cast<std::size_t>(config.limits.maxClusters)
                              : 64;
    return p;
}

}  // namespace pickline
