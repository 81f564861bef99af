#include "firmware/app/profiles/guava_pose_settings.hpp"

namespace pickline {

namespace {

using S = GuavaPoseSettings;

constexpr EnumName kCentres[] = {
    {"bounding_box", static_cast<int>(pipelines::FruitCentreMethod::kBoundingBox)},
    {"sphere_fit", static_cast<int>(pipelines::FruitCentreMethod::kSphereFit)},
    {"ransac_sphere", static_cast<int>(pipelines::FruitCentreMethod::kRansacSphere)},
};
constexpr EnumName kBranchDistances[] = {
    {"segment", static_cast<int>(pipelines::MotherBranchDistance::kSegment)},
    {"line", static_cast<int>(pipelines::MotherBranchDistance::kLine)},
};

constexpr KeySpec kKeys[] = {
    numberKey<&S::clusterTolerance_mm>("cluster_tolerance_mm", 0.1, 100, "mm",
                                       "Euclidean clustering: points closer than this join a fruit",
                                       "guava paper Sec. 2.2.2: 4 mm, after its ref. [4]"),
    numberKey<&S::minFruitPoints>("min_fruit_points", 1, 1000000, "points",
                                  "fruit clusters with fewer points are noise", "pipeline choice"),
    numberKey<&S::maxFruitPoints>("max_fruit_points", 16, 4000000, "points",
                                  "fruit points a frame may hold; more are dropped and reported",
                                  "a 45 mm guava at 550 mm is about 5000 D435i depth pixels"),
    enumKey<&S::centre>("centre", kCentres,
                        "fruit centre: cluster mean, least-squares sphere, or RANSAC sphere",
                        "guava paper Sec. 2.2.2 (bounding box, sphere fitting) and Sec. 3.2 (RANSAC)"),
    numberKey<&S::minRadius_mm>("min_radius_mm", 0, 1000, "mm",
                                "fitted spheres smaller than this fall back to the mean",
                                "guava fruits are 30-45 mm in radius"),
    numberKey<&S::maxRadius_mm>("max_radius_mm", 1, 1000, "mm",
                                "fitted spheres larger than this fall back to the mean",
                                "guava fruits are 30-45 mm in radius"),
    numberKey<&S::sphereInlier_mm>("sphere_inlier_mm", 0.1, 100, "mm",
                                   "distance from the sphere surface that counts as on it (RANSAC, confidence)",
                                   "about the depth noise at 1 m"),
    numberKey<&S::sphereIterations>("sphere_iterations", 1, 100000, "",
                                    "RANSAC sphere: 4-point candidates per fruit", "pipeline choice"),
    numberKey<&S::mergeFraction>("merge_fraction", 0, 2, "",
                                  "clusters whose sphere centres are closer than this times the larger "
                                  "radius are fragments of one fruit and are merged; 0 never merges",
                                  "pipeline choice: touching guavas are two radii apart"),
    numberKey<&S::mergeOnSphere>("merge_on_sphere", 0, 1, "",
                                  "overlapping clusters are also merged when this share of the smaller "
                                  "one's points lies on the larger one's sphere; 0 never",
                                  "pipeline choice: a small fragment's own sphere fit is poor"),
    numberKey<&S::minConfidence>("min_confidence", 0, 1, "",
                                 "sphere methods: clusters with a smaller share of points on the fitted "
                                 "sphere are not reported as fruits",
                                 "pipeline choice: fruit pixels on the leaf or branch behind an edge"),
    numberKey<&S::minFacing>("min_facing", -1, 1, "",
                             "sphere methods: a fit whose points are not on its camera side (mean cosine "
                             "of normal and view direction below this) has confidence 0",
                             "pipeline choice: a visible cap gives about 2/3, an arc fitted edge-on about 0"),
    numberKey<&S::maxBranchPoints>("max_branch_points", 16, 1000000, "points",
                                   "3D skeleton points a frame may hold; more are dropped and reported",
                                   "pipeline choice"),
    numberKey<&S::segmentInlier_mm>("segment_inlier_mm", 0.1, 1000, "mm",
                                    "RANSAC line segments: inlier distance from the line",
                                    "guava paper Sec. 2.2.3 Step 1: 15 mm"),
    numberKey<&S::segmentIterations>("segment_iterations", 1, 1000000, "",
                                     "RANSAC line segments: two-point candidates per segment",
                                     "guava paper Sec. 2.2.3 Step 2: N = 4000"),
    numberKey<&S::segmentMinInliers>("segment_min_inliers", 2, 1000000, "points",
                                     "a segment needs more inliers than this",
                                     "guava paper Sec. 2.2.3 Step 2: 40"),
    boolKey<&S::segmentRefit>("segment_refit", "refit each segment to its inliers by PCA",
                              "pipeline choice; the paper keeps the two-point line"),
    numberKey<&S::segmentConfidence>("segment_confidence", 0, 0.999999, "",
                                      "RANSAC line segments: stop drawing once a line with more "
                                      "inliers would have been drawn with this probability; 0 draws all",
                                      "pipeline choice (the usual RANSAC stopping rule); 0 is the paper's fixed N"),
    numberKey<&S::segmentMaxGap_mm>("segment_max_gap_mm", 0, 10000, "mm",
                                    "RANSAC line segments: a segment ends where its inliers leave a gap "
                                    "longer than this along the line; 0 keeps all inliers",
                                    "pipeline choice (the paper keeps all inliers, 0): a line through "
                                    "two branches is cut; 40 mm cut occluded branches short"),
    numberKey<&S::maxSegments>("max_segments", 1, 4096, "", "line segments per frame",
                               "pipeline choice"),
    numberKey<&S::seed>("seed", 0, 4294967295.0, "", "seed of the RANSAC generator, every frame",
                        "rules of the house 4: random steps take a seeded generator"),
    enumKey<&S::branchDistance>("branch_distance", kBranchDistances,
                                "mother branch by distance to the clipped segment or to its line",
                                "guava paper eq. 3 uses the line; the segment is a pipeline choice"),
    numberKey<&S::maxBranchDistance_mm>("max_branch_distance_mm", 1, 10000, "mm",
                                        "fruits farther from every segment get no mother branch",
                                        "radius plus stalk: 30-45 mm and 8-25 mm, with margin"),
    boolKey<&S::motherBranchAbove>("mother_branch_above",
                                   "only a segment passing above the fruit centre can be its mother branch",
                                   "guava paper Sec. 4.3: the mother branch tends to be above the fruit"),
};

constexpr SectionSpec kSection =
    sectionOf<S>("guava_pose", "guava fruit detection and pose pipeline (guava paper Sec. 2.2.2-2.2.4)", kKeys);

}  // namespace

const SectionSpec& guavaPoseSection() { return kSection; }

pipelines::GuavaPoseParams guavaPoseParams(const Config& config, const GuavaPoseSettings& s) {
    pipelines::GuavaPoseParams p;
    p.registration.minDepth_mm = config.registration.minDepth_mm;
    p.registration.maxDepth_mm = config.registration.maxDepth_mm;
    p.maxFruitPoints = s.maxFruitPoints;
    p.clustering.tolerance_mm = static_cast<float>(s.clusterTolerance_mm);
    p.clustering.minClusterSize = s.minFruitPoints;
    p.maxFruits = config.limits.maxFruits > 0 ? static_cast<std::size_t>(config.limits.maxFruits) : 256;
    p.centre = s.centre;
    p.minRadius_mm = s.minRadius_mm;
    p.maxRadius_mm = s.maxRadius_mm;
    p.sphereInlier_mm = s.sphereInlier_mm;
    p.sphereIterations = s.sphereIterations;
    p.mergeFraction = s.mergeFraction;
    p.mergeOnSphere = s.mergeOnSphere;
    p.minConfidence = s.minConfidence;
    p.minFacing = s.minFacing;
    p.maxBranchPoints = s.maxBranchPoints;
    p.segments.inlierThreshold_mm = static_cast<float>(s.segmentInlier_mm);
    p.segments.iterations = s.segmentIterations;
    p.segments.minInliers = s.segmentMinInliers;
    p.segments.refit = s.segmentRefit;
    p.segments.confidence = s.segmentConfidence;
    p.segments.maxGap_mm = static_cast<float>(s.segmentMaxGap_mm);
    p.maxSegments = s.maxSegments;
    p.seed = s.seed;
    p.branchDistance = s.branchDistance;
    p.maxBranchDistance_mm = s.maxBranchDistance_mm;
    p.motherBranchAbove = s.motherBranchAbove;
    return p;
}

}  // namespace pickline
