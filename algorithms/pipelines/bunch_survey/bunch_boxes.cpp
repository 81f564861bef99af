#include "algorithms/pipelines/bunch_survey/bunch_boxes.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>

#include "algorithms/fitting/jacobi_eigen.hpp"

namespace pickline::pipelines {

namespace {

// Largest component positive (the first of equal magnitudes), so the axes do not flip with noise.
Eigen::Vector3d signed_(const Eigen::Vector3d& v) noexcept {
    int k = 0;
    for (int i = 1; i < 3; ++i) {
        if (std::fabs(v(i)) > std::fabs(v(k))) k = i;
    }
    return v(k) < 0.0 ? Eigen::Vector3d(-v) : v;
}

}  // namespace

Status BunchBoxes::configure(const BunchBoxParams& params, Arena& arena) noexcept {
    if (!(params.dbscan.eps_mm > 0.0f) || params.dbscan.minPts < 1) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange, "bunch boxes: eps %g mm must be > 0 and minPts %u >= 1",
                             static_cast<double>(params.dbscan.eps_mm), params.dbscan.minPts);
    }
    if (!(params.boxPadding_mm >= 0.0f && params.boxPadding_mm < 1000.0f)) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange, "bunch boxes: boxPadding_mm %g must be in [0, 1000)",
                             static_cast<double>(params.boxPadding_mm));
    }
    if (!(params.touchTolerance_mm >= 0.0f && params.touchTolerance_mm < 1000.0f) ||
        !(params.maxRadius_mm > 0.0f && params.maxRadius_mm < 1000.0f)) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange,
                             "bunch boxes: touchTolerance_mm %g must be in [0, 1000) and maxRadius_mm %g in (0, 1000)",
                             static_cast<double>(params.touchTolerance_mm), static_cast<double>(params.maxRadius_mm));
    }
    if (params.maxFruits == 0 || params.maxBunches == 0) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange, "bunch boxes: maxFruits %zu and maxBunches %zu must be >= 1",
                             params.maxFruits, params.maxBunches);
    }
    params_ = params;
    PICKLINE_TRY(dbscan_.configure(params.maxFruits, arena));
    auto labels = arena.allocate<std::int32_t>(params.maxFruits, "bunch_boxes.labels");
    if (!labels) return std::unexpected(labels.error());
    labels_ = *labels;
    // DBSCAN finds at most maxFruits clusters; every one is boxed before the order picks the output.
    auto all = arena.allocate<BunchBox>(params.maxFruits, "bunch_boxes.all");
    if (!all) return std::unexpected(all.error());
    all_ = *all;
    auto order = arena.allocate<std::uint32_t>(params.maxFruits, "bunch_boxes.order");
    if (!order) return std::unexpected(order.error());
    byOrder_ = *order;
    if (params.linkage == BunchLinkage::kTouching) {
        PICKLINE_TRY(grid_.configure(params.maxFruits, arena));
        for (std::span<float>* a : {&sx_, &sy_, &sz_, &radius_}) {
            auto f = arena.allocate<float>(params.maxFruits, "bunch_boxes.spheres");
            if (!f) return std::unexpected(f.error());
            *a = *f;
        }
        auto core = arena.allocate<std::uint8_t>(params.maxFruits, "bunch_boxes.core");
        if (!core) return std::unexpected(core.error());
        core_ = *core;
        auto queue = arena.allocate<std::uint32_t>(params.maxFruits, "bunch_boxes.queue");
        if (!queue) return std::unexpected(queue.error());
        queue_ = *queue;
    }
    return {};
}

Expected<clustering::DbscanResult> BunchBoxes::touching(const PointCloud& c, std::span<const float> radius_mm) noexcept {
    const std::size_t n = c.size();
    if (radius_mm.size() < n) {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument, "bunch boxes: %zu radii for %zu fruit centres",
                             radius_mm.size(), n);
    }
    const float maxR = params_.maxRadius_mm;
    const float tol = params_.touchTolerance_mm;
    for (std::size_t i = 0; i < n; ++i) {
        const float r = radius_mm[i];
        if (!std::isfinite(r)) {
            return PICKLINE_FAIL(ErrorCode::kInvalidArgument, "bunch boxes: fruit %zu has radius %g", i,
                                 static_cast<double>(r));
        }
        radius_[i] = std::clamp(r, 0.0f, maxR);
        float scale = 1.0f;
        if (params_.surfacePoints) {
            const float range = std::sqrt(c.x()[i] * c.x()[i] + c.y()[i] * c.y()[i] + c.z()[i] * c.z()[i]);
            if (range > 0.0f) scale = (range + radius_[i]) / range;
        }
        sx_[i] = c.x()[i] * scale;
        sy_[i] = c.y()[i] * scale;
        sz_[i] = c.z()[i] * scale;
    }
    PICKLINE_TRY(grid_.build(sx_.data(), sy_.data(), sz_.data(), n,
                             std::max(2.0f * maxR + tol, clustering::GridIndex::kMinCellSize_mm)));
    // Every neighbour q of p is within r_p + maxR + tol <= the cell size of it.
    const auto forEachNeighbour = [&](std::uint32_t p, auto&& visit) noexcept {
        const float rp = radius_[p] + tol;
        const float reach = rp + maxR;
        grid_.forEachWithin(sx_[p], sy_[p], sz_[p], reach * reach, [&](std::uint32_t q, float d2) noexcept {
            const float limit = rp + radius_[q];
            if (d2 <= limit * limit) visit(q);
        });
    };
    clustering::DbscanResult result;
    const std::uint32_t count = static_cast<std::uint32_t>(n);
    for (std::uint32_t i = 0; i < count; ++i) {
        std::uint32_t withSelf = 0;
        forEachNeighbour(i, [&withSelf](std::uint32_t) noexcept { ++withSelf; });
        const bool core = params_.dbscan.core.isCore(withSelf, params_.dbscan.minPts);
        core_[i] = static_cast<std::uint8_t>(core ? 1 : 0);
        result.corePoints += core ? 1u : 0u;
    }
    result.clusterCount =
        clustering::detail::expandClusters(count, core_.data(), labels_.data(), queue_.data(), forEachNeighbour);
    for (std::uint32_t i = 0; i < count; ++i) {
        if (labels_[i] == clustering::kNoise) ++result.noisePoints;
    }
    return result;
}

void BunchBoxes::boxOf(const PointCloud& c, std::int32_t id, BunchBox& box) const noexcept {
    const float inf = std::numeric_limits<float>::infinity();
    Eigen::Vector3f lo(inf, inf, inf);
    Eigen::Vector3f hi(-inf, -inf, -inf);
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    std::uint32_t n = 0;
    for (std::size_t i = 0; i < c.size(); ++i) {
        if (labels_[i] != id) continue;
        const Eigen::Vector3f p(c.x()[i], c.y()[i], c.z()[i]);
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
        sum += p.cast<double>();
        ++n;
    }
    const Eigen::Vector3d mean = sum / static_cast<double>(n);
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (std::size_t i = 0; i < c.size(); ++i) {
        if (labels_[i] != id) continue;
        const Eigen::Vector3d d = Eigen::Vector3d(c.x()[i], c.y()[i], c.z()[i]) - mean;
        cov += d * d.transpose();
    }
    cov /= static_cast<double>(n);
    const fitting::SymmetricEigen3 e = fitting::jacobiEigen3(cov);
    Eigen::Matrix3d axes;
    axes.col(0) = signed_(e.vectors.col(0));
    axes.col(1) = signed_(e.vectors.col(1));
    axes.col(2) = axes.col(0).cross(axes.col(1));
    Eigen::Vector3d amin = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
    Eigen::Vector3d amax = -amin;
    for (std::size_t i = 0; i < c.size(); ++i) {
        if (labels_[i] != id) continue;
        const Eigen::Vector3d a = axes.transpose() * (Eigen::Vector3d(c.x()[i], c.y()[i], c.z()[i]) - mean);
        amin = amin.cwiseMin(a);
        amax = amax.cwiseMax(a);
    }
    const float pad = params_.boxPadding_mm;
    box.id = id;
    box.fruitCount = n;
    box.min_mm = lo - Eigen::Vector3f::Constant(pad);
    box.max_mm = hi + Eigen::Vector3f::Constant(pad);
    box.obbAxes = axes.cast<float>();
    box.obbCentre_mm = (mean + axes * (0.5 * (amin + amax))).cast<float>();
    box.obbHalfExtent_mm = (0.5 * (amax - amin)).cast<float>() + Eigen::Vector3f::Constant(pad);
    box.distance_mm = box.centre_mm().norm();
}

Expected<BunchBoxStats> BunchBoxes::process(const PointCloud& centres, std::span<const float> radius_mm,
                                            std::span<BunchBox> out) noexcept {
    if (centres.size() > params_.maxFruits) {
        return PICKLINE_FAIL(ErrorCode::kCapacity, "bunch boxes: %zu fruit centres, configured for %zu",
                             centres.size(), params_.maxFruits);
    }
    BunchBoxStats stats;
    if (centres.empty()) return stats;
    auto clusters = params_.linkage == BunchLinkage::kTouching ? touching(centres, radius_mm)
                                                               : dbscan_.process(centres, params_.dbscan, labels_);
    if (!clusters) return std::unexpected(clusters.error());
    stats.noise = clusters->noisePoints;
    const std::uint32_t count = clusters->clusterCount;
    for (std::uint32_t id = 0; id < count; ++id) {
        boxOf(centres, static_cast<std::int32_t>(id), all_[id]);
        byOrder_[id] = id;
    }
    std::sort(byOrder_.begin(), byOrder_.begin() + count, [this](std::uint32_t a, std::uint32_t b) {
        const BunchBox& p = all_[a];
        const BunchBox& q = all_[b];
        if (p.fruitCount != q.fruitCount) return p.fruitCount > q.fruitCount;
        if (p.distance_mm != q.distance_mm) return p.distance_mm < q.distance_mm;
        return a < b;
    });
    const std::uint32_t room = static_cast<std::uint32_t>(std::min<std::size_t>(out.size(), params_.maxBunches));
    stats.bunches = std::min(count, room);
    stats.overflow = count - stats.bunches;
    for (std::uint32_t k = 0; k < stats.bunches; ++k) {
        out[k] = all_[byOrder_[k]];
        out[k].order = static_cast<std::int32_t>(k);
    }
    return stats;
}

}  // namespace pickline::pipelines
