#include "algorithms/pipelines/guava_pose/guava_pose_pipeline.hpp"

#include <cmath>

#include "algorithms/core/labels.hpp"

namespace pickline::pipelines {

namespace {

// Marks a merged root's new id in parent_ while the other entries still name their root.
constexpr std::uint32_t kRootMark = 0x80000000u;

Expected<LabelView> carveLabelMap(Arena& arena, int width, int height, const char* name) noexcept {
    const auto pixels = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
    auto span = arena.allocate<std::uint8_t>(pixels, name);
    if (!span) return std::unexpected(span.error());
    return LabelView::packed(span->data(), width, height);
}

template <typename T>
Status carve(Arena& arena, std::size_t count, const char* name, std::span<T>& out) noexcept {
    auto span = arena.allocate<T>(count, name);
    if (!span) return std::unexpected(span.error());
    out = *span;
    return {};
}

// Half the larger silhouette extent (x or y) of the cluster: the radius seen from the camera.
double silhouetteRadius(const fitting::PointSubset& points) noexcept {
    double lo[2] = {0.0, 0.0};
    double hi[2] = {0.0, 0.0};
    for (std::size_t k = 0; k < points.index.size(); ++k) {
        const Eigen::Vector3d p = points.at(k);
        for (int a = 0; a < 2; ++a) {
            if (k == 0 || p(a) < lo[a]) lo[a] = p(a);
            if (k == 0 || p(a) > hi[a]) hi[a] = p(a);
        }
    }
    const double wx = hi[0] - lo[0];
    const double wy = hi[1] - lo[1];
    return 0.5 * (wx > wy ? wx : wy);
}

// Mean cosine between the sphere's outward normal at each point and the direction to the camera:
// about 2/3 for the visible cap of a fruit, near 0 for an arc of points that only fits a sphere
// edge-on (a fruit's silhouette traced on the leaf behind it by misregistered labels).
double facingShare(const fitting::PointSubset& points, const fitting::Sphere& sphere) noexcept {
    const std::size_t n = points.index.size();
    if (n == 0 || !(sphere.radius_mm > 0.0)) return 0.0;
    double sum = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
        const Eigen::Vector3d p = points.at(k);
        const double range = p.norm();
        if (range > 0.0) sum += -(p - sphere.centre_mm).dot(p) / (range * sphere.radius_mm);
    }
    return sum / static_cast<double>(n);
}

}  // namespace

Status GuavaPosePipeline::configure(const GuavaPoseParams& params, const CameraModel& depthCamera,
                                    const CameraModel& colourCamera,
                                    const RigidTransform& colourFromDepth, Arena& arena) noexcept {
    if (params.maxFruitPoints == 0 || params.maxBranchPoints == 0 || params.maxFruits == 0 ||
        params.maxSegments == 0) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange, "guava pose: every capacity must be at least 1");
    }
    if (!(params.minRadius_mm >= 0.0) || !(params.maxRadius_mm > params.minRadius_mm) ||
        !(params.sphereInlier_mm > 0.0) || !(params.maxBranchDistance_mm > 0.0) ||
        !(params.mergeFraction >= 0.0) || !(params.mergeOnSphere >= 0.0 && params.mergeOnSphere <= 1.0) || !(params.minConfidence >= 0.0 && params.minConfidence <= 1.0)) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange,
                             "guava pose: radius limits %g..%g mm, sphere inlier %g mm and branch "
                             "distance %g mm must be positive and increasing, merge fraction %g not "
                             "negative, merge share %g and minimum confidence %g within 0..1",
                             params.minRadius_mm, params.maxRadius_mm, params.sphereInlier_mm,
                             params.maxBranchDistance_mm, params.mergeFraction, params.mergeOnSphere,
                             params.minConfidence);
    }
    params_ = params;
    PICKLINE_TRY(registration_.configure(params.registration, depthCamera, colourCamera,
                                         colourFromDepth, arena));
    const int w = depthCamera.intrinsics.width;
    const int h = depthCamera.intrinsics.height;
    auto mask = carveLabelMap(arena, w, h, "guava_pose.mask");
    if (!mask) return std::unexpected(mask.error());
    mask_ = *mask;
    auto skeleton = carveLabelMap(arena, w, h, "guava_pose.skeleton");
    if (!skeleton) return std::unexpected(skeleton.error());
    skeleton_ = *skeleton;

    auto fruitCloud = PointCloud::create(arena, params.maxFruitPoints, "guava_pose.fruit_points");
    if (!fruitCloud) return std::unexpected(fruitCloud.error());
    fruitCloud_ = *fruitCloud;
    PICKLINE_TRY(carve(arena, params.maxFruitPoints, "guava_pose.fruit_labels", fruitLabels_));
    PICKLINE_TRY(carve(arena, params.maxFruitPoints, "guava_pose.cluster_order", clusterOrder_));
    PICKLINE_TRY(carve(arena, params.maxFruits + 1, "guava_pose.cluster_start", clusterStart_));
    PICKLINE_TRY(carve(arena, params.maxFruits, "guava_pose.cluster_fill", clusterFill_));
    PICKLINE_TRY(carve(arena, params.maxFruits, "guava_pose.candidates", candidates_));
    PICKLINE_TRY(carve(arena, params.maxFruits, "guava_pose.parent", parent_));
    PICKLINE_TRY(clustering_.configure(params.maxFruitPoints, arena));
    fitting::RansacSphereParams sphere;
    sphere.iterations = params.sphereIterations;
    sphere.inlierThreshold_mm = params.sphereInlier_mm;
    sphere.minRadius_mm = params.minRadius_mm;
    sphere.maxRadius_mm = params.maxRadius_mm;
    sphere.maxPoints = params.maxFruitPoints;
    PICKLINE_TRY(ransacSphere_.configure(sphere, arena));

    PICKLINE_TRY(thinning_.configure(params.thinning, w, h, arena));
    auto branchCloud = PointCloud::create(arena, params.maxBranchPoints, "guava_pose.branch_points");
    if (!branchCloud) return std::unexpected(branchCloud.error());
    branchCloud_ = *branchCloud;
    fitting::RansacSegmentsParams segments = params.segments;
    segments.maxPoints = params.maxBranchPoints;
    segments.maxSegments = params.maxSegments;
    PICKLINE_TRY(segmenter_.configure(segments, arena));
    PICKLINE_TRY(carve(arena, params.maxSegments, "guava_pose.segments", segments_));
    segmentCount_ = 0;
    return {};
}

void GuavaPosePipeline::makeMask(std::uint8_t label) noexcept {
    const ConstLabelView aligned = registration_.alignedLabels();
    for (int y = 0; y < aligned.height(); ++y) {
        const std::uint8_t* in = aligned.row(y);
        std::uint8_t* out = mask_.row(y);
        for (int x = 0; x < aligned.width(); ++x) out[x] = in[x] == label ? 1 : 0;
    }
}

// Counting sort of the point indices by cluster (index order kept within a cluster).
void GuavaPosePipeline::groupClusters(std::uint32_t clusterCount) noexcept {
    for (std::uint32_t c = 0; c <= clusterCount; ++c) clusterStart_[c] = 0;
    const std::size_t n = fruitCloud_.size();
    for (std::size_t i = 0; i < n; ++i) {
        if (fruitLabels_[i] >= 0) ++clusterStart_[static_cast<std::size_t>(fruitLabels_[i]) + 1];
    }
    for (std::uint32_t c = 0; c < clusterCount; ++c) {
        clusterStart_[c + 1] += clusterStart_[c];
        clusterFill_[c] = clusterStart_[c];
    }
    for (std::size_t i = 0; i < n; ++i) {
        if (fruitLabels_[i] < 0) continue;
        clusterOrder_[clusterFill_[static_cast<std::size_t>(fruitLabels_[i])]++] = static_cast<std::uint32_t>(i);
    }
}

FruitPose GuavaPosePipeline::centreOf(std::uint32_t cluster, std::uint32_t& fallbacks) noexcept {
    const std::uint32_t begin = clusterStart_[cluster];
    const std::uint32_t end = clusterStart_[cluster + 1];
    const fitting::PointSubset points{fruitCloud_.x(), fruitCloud_.y(), fruitCloud_.z(),
                                      std::span<const std::uint32_t>(clusterOrder_).subspan(begin, end - begin)};
    FruitPose fruit;
    fruit.id = static_cast<std::int32_t>(cluster);
    bool fitted = false;
    fitting::Sphere sphere;
    if (params_.centre == FruitCentreMethod::kSphereFit) {
        auto s = fitting::fitSphereLeastSquares(points);
        if (s) {
            sphere = *s;
            fitted = true;
        }
    } else if (params_.centre == FruitCentreMethod::kRansacSphere) {
        auto s = ransacSphere_.fit(points, random_);
        if (s) {
            sphere = s->sphere;
            fitted = true;
        }
    }
    fitted = fitted && sphere.radius_mm >= params_.minRadius_mm && sphere.radius_mm <= params_.maxRadius_mm;
    if (fitted) {
        fruit.centre_mm = sphere.centre_mm.cast<float>();
        fruit.radius_mm = static_cast<float>(sphere.radius_mm);
        const bool facing = facingShare(points, sphere) >= params_.minFacing;
        fruit.confidence =
            facing ? static_cast<float>(fitting::sphereInlierShare(points, sphere, params_.sphereInlier_mm)) : 0.0f;
        return fruit;
    }
    if (params_.centre != FruitCentreMethod::kBoundingBox) ++fallbacks;
    fruit.centre_mm = fitting::meanCentre(points).cast<float>();
    fruit.radius_mm = static_cast<float>(silhouetteRadius(points));
    fruit.flags = kFruitPoseRadiusEstimated;
    fruit.confidence = 0.0f;
    return fruit;
}

// Clusters i and j (both with a fitted sphere) are one fruit when their centres nearly coincide,
// or, for overlapping spheres, when the smaller cluster's points lie on the larger one's sphere (a
// small fragment's own fit is poor; a touching neighbour's points are on their own sphere).
bool GuavaPosePipeline::fragmentsOfOneFruit(std::uint32_t i, std::uint32_t j) const noexcept {
    const FruitPose& a = candidates_[i];
    const FruitPose& b = candidates_[j];
    const double ra = static_cast<double>(a.radius_mm);
    const double rb = static_cast<double>(b.radius_mm);
    const double d = (a.centre_mm - b.centre_mm).cast<double>().norm();
    if (d < params_.mergeFraction * (ra > rb ? ra : rb)) return true;
    if (!(params_.mergeOnSphere > 0.0) || d >= ra + rb) return false;
    const std::uint32_t ni = clusterStart_[i + 1] - clusterStart_[i];
    const std::uint32_t nj = clusterStart_[j + 1] - clusterStart_[j];
    const std::uint32_t small = ni < nj ? i : j;
    const FruitPose& big = ni < nj ? b : a;
    const std::uint32_t begin = clusterStart_[small];
    const fitting::PointSubset points{
        fruitCloud_.x(), fruitCloud_.y(), fruitCloud_.z(),
        std::span<const std::uint32_t>(clusterOrder_).subspan(begin, clusterStart_[small + 1] - begin)};
    const fitting::Sphere sphere{big.centre_mm.cast<double>(), static_cast<double>(big.radius_mm)};
    return fitting::sphereInlierShare(points, sphere, 2.0 * params_.sphereInlier_mm) >= params_.mergeOnSphere;
}

std::uint32_t GuavaPosePipeline::rootOf(std::uint32_t c) noexcept {
    while (parent_[c] != c) {
        parent_[c] = parent_[parent_[c]];
        c = parent_[c];
    }
    return c;
}

// Joins clusters whose fitted spheres nearly coincide, relabels the points with the merged ids
// (in order of their lowest cluster) and groups them again. Returns the merged cluster count.
std::uint32_t GuavaPosePipeline::mergeFragments(std::uint32_t clusters) noexcept {
    if (!(params_.mergeFraction > 0.0) && !(params_.mergeOnSphere > 0.0)) return clusters;
    bool any = false;
    for (std::uint32_t c = 0; c < clusters; ++c) parent_[c] = c;
    for (std::uint32_t i = 0; i < clusters; ++i) {
        const FruitPose& a = candidates_[i];
        if ((a.flags & kFruitPoseRadiusEstimated) != 0) continue;
        for (std::uint32_t j = i + 1; j < clusters; ++j) {
            const FruitPose& b = candidates_[j];
            if ((b.flags & kFruitPoseRadiusEstimated) != 0) continue;
            if (!fragmentsOfOneFruit(i, j)) continue;
            const std::uint32_t ri = rootOf(i);
            const std::uint32_t rj = rootOf(j);
            if (ri == rj) continue;
            parent_[ri > rj ? ri : rj] = ri < rj ? ri : rj;
            any = true;
        }
    }
    if (!any) return clusters;
    // Every cluster straight to its root, the set's lowest cluster; then, in cluster order, roots
    // take the next id and the others their (earlier) root's.
    for (std::uint32_t c = 0; c < clusters; ++c) parent_[c] = rootOf(c);
    std::uint32_t next = 0;
    for (std::uint32_t c = 0; c < clusters; ++c) {
        parent_[c] = parent_[c] == c ? kRootMark | next++ : parent_[parent_[c]];
    }
    for (std::size_t i = 0; i < fruitCloud_.size(); ++i) {
        if (fruitLabels_[i] < 0) continue;
        fruitLabels_[i] = static_cast<std::int32_t>(parent_[static_cast<std::size_t>(fruitLabels_[i])] & ~kRootMark);
    }
    groupClusters(next);
    return next;
}

void GuavaPosePipeline::attachBranch(FruitPose& fruit) const noexcept {
    const Eigen::Vector3d c = fruit.centre_mm.cast<double>();
    double bestDistance = 0.0;
    std::int32_t best = -1;
    Eigen::Vector3d nearest = Eigen::Vector3d::Zero();
    for (std::uint32_t k = 0; k < segmentCount_; ++k) {
        const fitting::Segment3& s = segments_[k];
        const Eigen::Vector3d n = params_.branchDistance == MotherBranchDistance::kLine
                                      ? s.nearestOnLine(c)
                                      : s.nearestOnSegment(c);
        const double d = (c - n).norm();
        // Guava paper Sec. 4.3: the mother branch tends to be above the fruit.
        if (params_.motherBranchAbove && (n - c).dot(params_.segments.up) < 0.0) continue;
        if (best < 0 || d < bestDistance) {
            best = static_cast<std::int32_t>(k);
            bestDistance = d;
            nearest = n;
        }
    }
    if (best >= 0 && bestDistance <= params_.maxBranchDistance_mm && bestDistance > 0.0) {
        fruit.branchId = best;
        fruit.approach = ((c - nearest) / bestDistance).cast<float>();
        return;
    }
    fruit.branchId = -1;
    fruit.flags = static_cast<std::uint8_t>(fruit.flags | kFruitPoseNoBranch);
    const double range = c.norm();
    fruit.approach = range > 0.0 ? Eigen::Vector3f((-c / range).cast<float>()) : Eigen::Vector3f(0.0f, 0.0f, -1.0f);
}

Expected<GuavaPoseReport> GuavaPosePipeline::process(ConstDepthView depth, ConstLabelView colourLabels,
                                                     std::span<FruitPose> fruits,
                                                     const StageHooks& hooks) noexcept {
    GuavaPoseReport report;
    segmentCount_ = 0;
    random_ = Random(params_.seed);
    {
        HookedStage stage(hooks, "registration");
        auto r = registration_.process(depth, colourLabels);
        if (!r) return std::unexpected(r.error());
        report.registration = *r;
    }
    {
        HookedStage stage(hooks, "fruit_points");
        makeMask(kLabelFruit);
        auto p = registration::maskToPoints(mask_, registration_.xyz(), fruitCloud_);
        if (!p) return std::unexpected(p.error());
        report.fruitPoints = *p;
    }
    {
        HookedStage stage(hooks, "fruit_clusters");
        auto c = clustering_.process(fruitCloud_, params_.clustering, fruitLabels_);
        if (!c) return std::unexpected(c.error());
        report.clustering = *c;
    }
    {
        HookedStage stage(hooks, "thinning");
        makeMask(kLabelTwig);
        PICKLINE_TRY(thinning_.process(mask_, skeleton_));
    }
    {
        HookedStage stage(hooks, "branch_points");
        auto p = registration::maskToPoints(skeleton_, registration_.xyz(), branchCloud_);
        if (!p) return std::unexpected(p.error());
        report.branchPoints = *p;
        report.skeletonPixels = p->maskPixels;
    }
    {
        HookedStage stage(hooks, "segments");
        auto s = segmenter_.detect(branchCloud_, random_, segments_);
        if (!s) return std::unexpected(s.error());
        report.segments = *s;
        segmentCount_ = s->segments;
    }
    {
        HookedStage stage(hooks, "poses");
        // Clusters beyond the capacity keep their points but get no pose (counted).
        std::uint32_t clusters = report.clustering.clusterCount;
        if (clusters > params_.maxFruits) {
            report.overflow += clusters - static_cast<std::uint32_t>(params_.maxFruits);
            clusters = static_cast<std::uint32_t>(params_.maxFruits);
            for (std::size_t i = 0; i < fruitCloud_.size(); ++i) {
                if (fruitLabels_[i] >= static_cast<std::int32_t>(clusters)) fruitLabels_[i] = clustering::kNoise;
            }
        }
        groupClusters(clusters);
        std::uint32_t fallbacks = 0;
        for (std::uint32_t c = 0; c < clusters; ++c) candidates_[c] = centreOf(c, fallbacks);
        const std::uint32_t merged = mergeFragments(clusters);
        if (merged != clusters) {
            report.merged = clusters - merged;
            clusters = merged;
            fallbacks = 0;
            for (std::uint32_t c = 0; c < clusters; ++c) candidates_[c] = centreOf(c, fallbacks);
        }
        report.fallbacks = fallbacks;
        const bool sphere = params_.centre != FruitCentreMethod::kBoundingBox;
        for (std::uint32_t c = 0; c < clusters; ++c) {
            FruitPose fruit = candidates_[c];
            if (sphere && static_cast<double>(fruit.confidence) < params_.minConfidence) {
                ++report.rejected;
                continue;
            }
            if (report.fruits >= fruits.size()) {
                ++report.overflow;
                continue;
            }
            fruit.id = static_cast<std::int32_t>(report.fruits);
            attachBranch(fruit);
            report.noBranch += (fruit.flags & kFruitPoseNoBranch) != 0 ? 1u : 0u;
            fruits[report.fruits++] = fruit;
        }
    }
    report.partial = report.fruitPoints.overflow > 0 || report.branchPoints.overflow > 0 ||
                     report.segments.overflow > 0 || report.overflow > 0;
    return report;
}

}  // namespace pickline::pipelines
