#include "algorithms/pipelines/citrus_fruit/citrus_fruit_pipeline.hpp"

#include <algorithm>
#include <cmath>

#include "algorithms/core/labels.hpp"

namespace pickline::pipelines {

Status CitrusFruitPipeline::configure(const CitrusFruitParams& params, const CameraModel& depthCamera,
                                      const CameraModel& colourCamera, const RigidTransform& colourFromDepth,
                                      Arena& arena) noexcept {
    if (params.pixelStride < 1 || params.pixelStride > 8) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange, "citrus fruit: pixel stride %d must be 1..8",
                             params.pixelStride);
    }
    if (params.minClusterPoints < 4 || !(params.minRadius_mm > 0.0 && params.minRadius_mm < params.maxRadius_mm)) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange,
                             "citrus fruit: min cluster points %u must be >= 4 and 0 < min radius < max radius",
                             params.minClusterPoints);
    }
    params_ = params;
    PICKLINE_TRY(registration_.configure(params.registration, depthCamera, colourCamera, colourFromDepth, arena));
    const std::size_t maxPoints = params.clustering.maxPoints;
    auto cloud = PointCloud::create(arena, maxPoints, "citrus_fruit.candidates");
    if (!cloud) return std::unexpected(cloud.error());
    cloud_ = *cloud;
    PICKLINE_TRY(clustering_.configure(params.clustering, arena));
    auto labels = arena.allocate<std::int32_t>(maxPoints, "citrus_fruit.cluster_labels");
    if (!labels) return std::unexpected(labels.error());
    labels_ = *labels;
    auto start = arena.allocate<std::uint32_t>(params.clustering.maxClusters + 1, "citrus_fruit.cluster_start");
    if (!start) return std::unexpected(start.error());
    clusterStart_ = *start;
    auto members = arena.allocate<std::uint32_t>(maxPoints, "citrus_fruit.cluster_points");
    if (!members) return std::unexpected(members.error());
    clusterPoints_ = *members;
    auto res = arena.allocate<double>(maxPoints, "citrus_fruit.sphere_residuals");
    if (!res) return std::unexpected(res.error());
    residuals_ = *res;
    auto keep = arena.allocate<std::uint8_t>(maxPoints, "citrus_fruit.sphere_inliers");
    if (!keep) return std::unexpected(keep.error());
    keep_ = *keep;
    return {};
}

void CitrusFruitPipeline::gatherCandidates(CitrusFruitReport& report) noexcept {
    cloud_.clear();
    const ConstLabelView aligned = registration_.alignedLabels();
    const registration::XyzPlanes xyz = registration_.xyz();
    const int w = aligned.width();
    const int s = params_.pixelStride;
    for (int v = 0; v < aligned.height(); v += s) {
        const std::uint8_t* l = aligned.row(v);
        const float* xs = xyz.x_mm.row(v);
        const float* ys = xyz.y_mm.row(v);
        const float* zs = xyz.z_mm.row(v);
        for (int u = 0; u < w; u += s) {
            if (l[u] != kLabelFruit) continue;
            const auto pixel = static_cast<std::uint32_t>(v * w + u);
            if (cloud_.push(xs[u], ys[u], zs[u], pixel)) {
                ++report.candidates;
            } else {
                ++report.candidateOverflow;
            }
        }
    }
}

void CitrusFruitPipeline::localise(std::uint32_t clusters, std::span<FruitPose> fruits,
                                   CitrusFruitReport& report) noexcept {
    // Counting sort of the points by cluster.
    std::fill(clusterStart_.begin(), clusterStart_.begin() + clusters + 1, 0u);
    const std::size_t n = cloud_.size();
    for (std::size_t i = 0; i < n; ++i) {
        if (labels_[i] >= 0) ++clusterStart_[static_cast<std::size_t>(labels_[i]) + 1];
    }
    for (std::uint32_t c = 0; c < clusters; ++c) clusterStart_[c + 1] += clusterStart_[c];
    for (std::size_t i = 0; i < n; ++i) {
        if (labels_[i] < 0) continue;
        const auto c = static_cast<std::size_t>(labels_[i]);
        // clusterStart_[c] runs ahead while filling; restored below.
        clusterPoints_[clusterStart_[c]++] = static_cast<std::uint32_t>(i);
    }
    for (std::uint32_t c = clusters; c > 0; --c) clusterStart_[c] = clusterStart_[c - 1];
    clusterStart_[0] = 0;
    const float* x = cloud_.x();
    const float* y = cloud_.y();
    const float* z = cloud_.z();
    for (std::uint32_t c = 0; c < clusters; ++c) {
        const std::uint32_t begin = clusterStart_[c];
        const std::uint32_t count = clusterStart_[c + 1] - begin;
        if (count < params_.minClusterPoints) {
            ++report.smallClusters;
            continue;
        }
        const std::span<const std::uint32_t> idx{clusterPoints_.data() + begin, count};
        double mean[3] = {0.0, 0.0, 0.0};
        float minX = INFINITY, maxX = -INFINITY;
        for (const std::uint32_t i : idx) {
            mean[0] += static_cast<double>(x[i]);
            mean[1] += static_cast<double>(y[i]);
            mean[2] += static_cast<double>(z[i]);
            minX = std::min(minX, x[i]);
            maxX = std::max(maxX, x[i]);
        }
        for (double& m : mean) m /= static_cast<double>(count);
        FruitPose pose;
        pose.centre_mm = {static_cast<float>(mean[0]), static_cast<float>(mean[1]), static_cast<float>(mean[2])};
        pose.radius_mm = (maxX - minX) / 2.0f;
        pose.confidence = 1.0f;
        if (params_.localisation == CitrusLocalisation::kSphere) {
            Sphere s;
            const bool ok = fitSphere(x, y, z, idx, params_.sphere, residuals_, keep_, s) &&
                            s.radius >= params_.minRadius_mm && s.radius <= params_.maxRadius_mm;
            if (ok) {
                pose.centre_mm = {static_cast<float>(s.centre[0]), static_cast<float>(s.centre[1]),
                                  static_cast<float>(s.centre[2])};
                pose.radius_mm = static_cast<float>(s.radius);
            } else {
                ++report.sphereFallbacks;
            }
        }
        if (report.fruits >= fruits.size()) {
            ++report.fruitOverflow;
            continue;
        }
        pose.id = static_cast<std::int32_t>(report.fruits);
        fruits[report.fruits++] = pose;
    }
}

Expected<CitrusFruitReport> CitrusFruitPipeline::process(ConstDepthView depth, ConstLabelView colourLabels,
                                                         std::span<FruitPose> fruits,
                                                         const StageHooks& hooks) noexcept {
    CitrusFruitReport report;
    {
        HookedStage stage(hooks, "registration");
        auto r = registration_.process(depth, colourLabels);
        if (!r) return std::unexpected(r.error());
        report.registration = *r;
    }
    {
        HookedStage stage(hooks, "candidates");
        gatherCandidates(report);
    }
    {
        HookedStage stage(hooks, "clustering");
        auto c = clustering_.process(cloud_, labels_);
        if (!c) return std::unexpected(c.error());
        report.clustering = *c;
    }
    {
        HookedStage stage(hooks, "localisation");
        localise(report.clustering.clusterCount, fruits, report);
    }
    return report;
}

}  // namespace pickline::pipelines
