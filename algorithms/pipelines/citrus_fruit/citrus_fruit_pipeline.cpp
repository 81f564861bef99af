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
    if (!(params.duplicateShare >= 0.0) || !(params.duplicateResidual_mm >= 0.0)) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange,
                             "citrus fruit: duplicate share %g and duplicate residual %g mm must be >= 0",
                             params.duplicateShare, params.duplicateResidual_mm);
    }
    if (params.svm != nullptr && params.svm->features() != kCitrusFeatureSize) {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument, "citrus fruit: the SVM takes %zu features, the pipeline makes %zu",
                             params.svm->features(), kCitrusFeatureSize);
    }
    params_ = params;
    params_.normals.stride = params.pixelStride;
    projection_.configure(colourCamera.intrinsics);
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) rotation_[r * 3 + c] = static_cast<float>(colourFromDepth.rotation(r, c));
        translation_[r] = static_cast<float>(colourFromDepth.translation_mm(r));
    }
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
    const std::size_t maxClusters = params.clustering.maxClusters;
    auto clusters = arena.allocate<CitrusCluster>(maxClusters, "citrus_fruit.clusters");
    if (!clusters) return std::unexpected(clusters.error());
    clusters_ = *clusters;
    auto features = arena.allocate<float>(maxClusters * kCitrusFeatureSize, "citrus_fruit.features");
    if (!features) return std::unexpected(features.error());
    features_ = *features;
    clusterCount_ = 0;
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

void CitrusFruitPipeline::groupClusters(std::uint32_t clusters) noexcept {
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
}

void CitrusFruitPipeline::describe(ConstColourView colour, std::span<const std::uint32_t> idx, float* out,
                                   CitrusCluster& cluster) noexcept {
    const float* x = cloud_.x();
    const float* y = cloud_.y();
    const float* z = cloud_.z();
    // Mean colour and colour bounding box of the points' colour pixels.
    double sum[3] = {0.0, 0.0, 0.0};
    std::uint32_t seen = 0;
    int u0 = colour.width(), v0 = colour.height(), u1 = -1, v1 = -1;
    const float* R = rotation_;
    for (const std::uint32_t i : idx) {
        const float cx = R[0] * x[i] + R[1] * y[i] + R[2] * z[i] + translation_[0];
        const float cy = R[3] * x[i] + R[4] * y[i] + R[5] * z[i] + translation_[1];
        const float cz = R[6] * x[i] + R[7] * y[i] + R[8] * z[i] + translation_[2];
        float uf = 0.0f, vf = 0.0f;
        if (!projection_.nearestPixel(cx, cy, cz, uf, vf)) continue;
        const int u = static_cast<int>(uf);
        const int v = static_cast<int>(vf);
        const Rgb8 c = colour.row(v)[u];
        sum[0] += c.r;
        sum[1] += c.g;
        sum[2] += c.b;
        ++seen;
        u0 = std::min(u0, u);
        u1 = std::max(u1, u);
        v0 = std::min(v0, v);
        v1 = std::max(v1, v);
    }
    for (int k = 0; k < 3; ++k) out[k] = seen > 0 ? static_cast<float>(sum[k] / seen) : 0.0f;
    // The bounding box scaled to 32x32, bilinear with pixel centres aligned (as cv::resize).
    constexpr int kW = HogDescriptor::kWindow;
    Rgb8 patch[kW * kW] = {};
    if (seen > 0) {
        const float sx = static_cast<float>(u1 - u0 + 1) / static_cast<float>(kW);
        const float sy = static_cast<float>(v1 - v0 + 1) / static_cast<float>(kW);
        for (int i = 0; i < kW; ++i) {
            const float fy = (static_cast<float>(i) + 0.5f) * sy - 0.5f + static_cast<float>(v0);
            const int y0 = static_cast<int>(std::floor(fy));
            const float ay = fy - static_cast<float>(y0);
            const Rgb8* ra = colour.row(std::clamp(y0, v0, v1));
            const Rgb8* rb = colour.row(std::clamp(y0 + 1, v0, v1));
            for (int j = 0; j < kW; ++j) {
                const float fx = (static_cast<float>(j) + 0.5f) * sx - 0.5f + static_cast<float>(u0);
                const int x0 = static_cast<int>(std::floor(fx));
                const float ax = fx - static_cast<float>(x0);
                const int xa = std::clamp(x0, u0, u1);
                const int xb = std::clamp(x0 + 1, u0, u1);
                auto mix = [&](std::uint8_t Rgb8::*ch) {
                    const float top = (1.0f - ax) * static_cast<float>(ra[xa].*ch) + ax * static_cast<float>(ra[xb].*ch);
                    const float bottom = (1.0f - ax) * static_cast<float>(rb[xa].*ch) + ax * static_cast<float>(rb[xb].*ch);
                    return static_cast<std::uint8_t>(std::min(255.0f, (1.0f - ay) * top + ay * bottom + 0.5f));
                };
                patch[i * kW + j] = Rgb8{mix(&Rgb8::r), mix(&Rgb8::g), mix(&Rgb8::b)};
            }
        }
    }
    hog_.compute(patch, kW, std::span<float, HogDescriptor::kSize>(out + 3, HogDescriptor::kSize));
    cluster.withNormal = viewpointHistograms(
        cloud_, idx, registration_.xyz(), params_.normals,
        std::span<float, ViewpointHistograms::kSize>(out + 3 + HogDescriptor::kSize, ViewpointHistograms::kSize));
}

bool CitrusFruitPipeline::locateSphere(std::span<const std::uint32_t> idx, const double mean[3],
                                       FruitPose& pose) noexcept {
    // The camera sees a cap of the fruit: the fitted centre lies behind the cap's mean along the
    // viewing ray, by at most about one radius, and the radius is at least about half the cap's
    // width. A fit that breaks this (a flat or two-fruit cluster) is not used: the cap's mean is
    // moved back by half the extent radius (a hemisphere's mean lies r/2 in front of its centre)
    // instead.
    Sphere s;
    const double extent = static_cast<double>(pose.radius_mm);
    const double len = std::sqrt(mean[0] * mean[0] + mean[1] * mean[1] + mean[2] * mean[2]);
    const double ray[3] = {mean[0] / len, mean[1] / len, mean[2] / len};
    bool ok = fitSphere(cloud_.x(), cloud_.y(), cloud_.z(), idx, params_.sphere, residuals_, keep_, s) &&
              s.radius >= params_.minRadius_mm && s.radius <= params_.maxRadius_mm;
    if (ok) {
        const double d[3] = {s.centre[0] - mean[0], s.centre[1] - mean[1], s.centre[2] - mean[2]};
        const double behind = d[0] * ray[0] + d[1] * ray[1] + d[2] * ray[2];
        const double off = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        ok = behind > -2.0 && off <= 1.1 * s.radius + 2.0 && s.radius <= 1.6 * extent + 5.0 &&
             s.radius >= 0.6 * extent;
    }
    if (ok) {
        pose.centre_mm = {static_cast<float>(s.centre[0]), static_cast<float>(s.centre[1]),
                          static_cast<float>(s.centre[2])};
        pose.radius_mm = static_cast<float>(s.radius);
        return true;
    }
    const double back = 0.5 * extent;
    pose.centre_mm = {static_cast<float>(mean[0] + back * ray[0]), static_cast<float>(mean[1] + back * ray[1]),
                      static_cast<float>(mean[2] + back * ray[2])};
    return false;
}

double CitrusFruitPipeline::meanResidual(std::span<const std::uint32_t> idx, const FruitPose& fruit) const noexcept {
    const float* x = cloud_.x();
    const float* y = cloud_.y();
    const float* z = cloud_.z();
    const double c[3] = {static_cast<double>(fruit.centre_mm.x()), static_cast<double>(fruit.centre_mm.y()),
                         static_cast<double>(fruit.centre_mm.z())};
    double sum = 0.0;
    for (const std::uint32_t i : idx) {
        const double dx = static_cast<double>(x[i]) - c[0];
        const double dy = static_cast<double>(y[i]) - c[1];
        const double dz = static_cast<double>(z[i]) - c[2];
        sum += std::fabs(std::sqrt(dx * dx + dy * dy + dz * dz) - static_cast<double>(fruit.radius_mm));
    }
    return idx.empty() ? 0.0 : sum / static_cast<double>(idx.size());
}

void CitrusFruitPipeline::localise(std::uint32_t clusters, ConstColourView colour, std::span<FruitPose> fruits,
                                   CitrusFruitReport& report) noexcept {
    groupClusters(clusters);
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
        CitrusCluster& info = clusters_[clusterCount_];
        float* feature = features_.data() + clusterCount_ * kCitrusFeatureSize;
        ++clusterCount_;
        info = CitrusCluster{};
        info.points = count;
        info.first = begin;
        describe(colour, idx, feature, info);
        if (params_.svm != nullptr) {
            info.decision = params_.svm->decision({feature, kCitrusFeatureSize});
            info.accepted = info.decision > params_.svmThreshold;
        } else {
            info.accepted = true;
        }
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
        for (int k = 0; k < 3; ++k) info.centre_mm[k] = static_cast<float>(mean[k]);
        FruitPose pose;
        pose.centre_mm = {static_cast<float>(mean[0]), static_cast<float>(mean[1]), static_cast<float>(mean[2])};
        pose.radius_mm = (maxX - minX) / 2.0f;
        pose.confidence = params_.svm != nullptr ? static_cast<float>(1.0 / (1.0 + std::exp(-info.decision))) : 1.0f;
        const bool fellBack = params_.localisation == CitrusLocalisation::kSphere && !locateSphere(idx, mean, pose);
        info.fruit = pose;
        if (!info.accepted) {
            ++report.rejected;
            continue;
        }
        if (fellBack) ++report.sphereFallbacks;
    }
    // Duplicates: an accepted cluster whose fruit centre lies within duplicateShare of the radius
    // of a larger accepted cluster's fruit, and whose points lie on that fruit's sphere, is a
    // piece of that fruit (a leaf across it cut it in two); a touching neighbour is a radius sum
    // away and its points are off that sphere.
    if (params_.duplicateShare > 0.0) {
        for (std::size_t c = 0; c < clusterCount_; ++c) {
            CitrusCluster& piece = clusters_[c];
            if (!piece.accepted) continue;
            for (std::size_t d = 0; d < clusterCount_; ++d) {
                const CitrusCluster& whole = clusters_[d];
                if (d == c || !whole.accepted || whole.duplicate) continue;
                if (whole.points < piece.points || (whole.points == piece.points && d > c)) continue;
                const float gap = (piece.fruit.centre_mm - whole.fruit.centre_mm).norm();
                if (static_cast<double>(gap) < params_.duplicateShare * static_cast<double>(whole.fruit.radius_mm) &&
                    meanResidual({clusterPoints_.data() + piece.first, piece.points}, whole.fruit) <=
                        params_.duplicateResidual_mm) {
                    piece.duplicate = true;
                    break;
                }
            }
        }
    }
    for (std::size_t c = 0; c < clusterCount_; ++c) {
        const CitrusCluster& info = clusters_[c];
        if (!info.accepted) continue;
        if (info.duplicate) {
            ++report.duplicates;
            continue;
        }
        if (report.fruits >= fruits.size()) {
            ++report.fruitOverflow;
            continue;
        }
        FruitPose pose = info.fruit;
        pose.id = static_cast<std::int32_t>(report.fruits);
        fruits[report.fruits++] = pose;
    }
}

Expected<CitrusFruitReport> CitrusFruitPipeline::process(ConstDepthView depth, ConstColourView colour,
                                                         ConstLabelView colourLabels,
                                                         std::span<FruitPose> fruits,
                                                         const StageHooks& hooks) noexcept {
    CitrusFruitReport report;
    clusterCount_ = 0;
    if (colour.width() != colourLabels.width() || colour.height() != colourLabels.height()) {
        return PICKLINE_FAIL(ErrorCode::kFormat, "citrus fruit: colour %dx%d and label map %dx%d differ", colour.width(),
                             colour.height(), colourLabels.width(), colourLabels.height());
    }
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
        HookedStage stage(hooks, "classification");
        localise(report.clustering.clusterCount, colour, fruits, report);
    }
    return report;
}

}  // namespace pickline::pipelines
