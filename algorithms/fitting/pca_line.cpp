#include "algorithms/fitting/pca_line.hpp"

#include <cmath>

#include "algorithms/fitting/jacobi_eigen.hpp"

namespace pickline::fitting {

namespace {

bool usableLabel(std::int32_t label, std::uint32_t clusterCount) noexcept {
    return label >= 0 && static_cast<std::uint32_t>(label) < clusterCount;
}

// Sign rule of the header: toward up; perpendicular lines toward +x, then +z, then +y.
Eigen::Vector3d orient(const Eigen::Vector3d& d, const Eigen::Vector3d& up) noexcept {
    const double dot = d.dot(up);
    if (dot > 0.0) return d;
    if (dot < 0.0) return -d;
    if (d.x() != 0.0) return d.x() > 0.0 ? d : Eigen::Vector3d(-d);
    if (d.z() != 0.0) return d.z() > 0.0 ? d : Eigen::Vector3d(-d);
    return d.y() > 0.0 ? d : Eigen::Vector3d(-d);
}

}  // namespace

Status PcaLineFitter::configure(const PcaLineParams& params, Arena& arena) noexcept {
    if (params.maxClusters == 0 || params.maxClusters > 65536) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange, "pca line: maxClusters %zu not in 1..65536",
                             params.maxClusters);
    }
    if (params.minSupport < 2) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange,
                             "pca line: minSupport %u must be at least 2 points", params.minSupport);
    }
    if (!(std::isfinite(params.pickingOffset_mm) && params.pickingOffset_mm >= 0.0f)) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange, "pca line: pickingOffset_mm %g must be >= 0",
                             static_cast<double>(params.pickingOffset_mm));
    }
    const double upNorm = params.up.norm();
    if (!(std::isfinite(upNorm) && upNorm > 0.0)) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange, "pca line: the up vector must be non-zero");
    }
    params_ = params;
    up_ = params.up / upNorm;
    auto acc = arena.allocate<Accumulator>(params.maxClusters, "pca_line.accumulators");
    if (!acc) return std::unexpected(acc.error());
    auto confidence = arena.allocate<float>(params.maxClusters, "pca_line.confidence");
    if (!confidence) return std::unexpected(confidence.error());
    auto usable = arena.allocate<std::uint8_t>(params.maxClusters, "pca_line.usable");
    if (!usable) return std::unexpected(usable.error());
    acc_ = *acc;
    confidence_ = *confidence;
    usable_ = *usable;
    return {};
}

void PcaLineFitter::accumulateMeans(const PointCloud& cloud, std::span<const std::int32_t> labels,
                                    std::uint32_t clusterCount) noexcept {
    for (std::uint32_t c = 0; c < clusterCount; ++c) acc_[c] = Accumulator{};
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        if (!usableLabel(labels[i], clusterCount)) continue;
        Accumulator& a = acc_[static_cast<std::size_t>(labels[i])];
        a.sum[0] += static_cast<double>(cloud.x()[i]);
        a.sum[1] += static_cast<double>(cloud.y()[i]);
        a.sum[2] += static_cast<double>(cloud.z()[i]);
        ++a.count;
    }
    for (std::uint32_t c = 0; c < clusterCount; ++c) {
        Accumulator& a = acc_[c];
        const double m = a.count > 0 ? static_cast<double>(a.count) : 1.0;
        for (int k = 0; k < 3; ++k) a.mean[k] = a.sum[k] / m;
    }
}

void PcaLineFitter::accumulateCovariances(const PointCloud& cloud,
                                          std::span<const std::int32_t> labels,
                                          std::uint32_t clusterCount) noexcept {
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        if (!usableLabel(labels[i], clusterCount)) continue;
        Accumulator& a = acc_[static_cast<std::size_t>(labels[i])];
        const double dx = static_cast<double>(cloud.x()[i]) - a.mean[0];
        const double dy = static_cast<double>(cloud.y()[i]) - a.mean[1];
        const double dz = static_cast<double>(cloud.z()[i]) - a.mean[2];
        a.cov[0] += dx * dx;
        a.cov[1] += dx * dy;
        a.cov[2] += dx * dz;
        a.cov[3] += dy * dy;
        a.cov[4] += dy * dz;
        a.cov[5] += dz * dz;
    }
}

bool PcaLineFitter::solveDirection(Accumulator& a, float& confidence) const noexcept {
    const double m = static_cast<double>(a.count);
    Eigen::Matrix3d c;
    c << a.cov[0] / m, a.cov[1] / m, a.cov[2] / m,  //
        a.cov[1] / m, a.cov[3] / m, a.cov[4] / m,   //
        a.cov[2] / m, a.cov[4] / m, a.cov[5] / m;
    const SymmetricEigen3 eig = jacobiEigen3(c);
    double l[3];
    for (int k = 0; k < 3; ++k) l[k] = eig.values(k) > 0.0 ? eig.values(k) : 0.0;
    const double total = l[0] + l[1] + l[2];
    if (!(total > 0.0)) return false;
    confidence = static_cast<float>(l[0] / total);
    const Eigen::Vector3d d = orient(eig.vectors.col(0).normalized(), up_);
    for (int k = 0; k < 3; ++k) a.direction[k] = d(k);
    a.tMin = 0.0;
    a.tMax = 0.0;
    return true;
}

void PcaLineFitter::accumulateExtents(const PointCloud& cloud, std::span<const std::int32_t> labels,
                                      std::uint32_t clusterCount) noexcept {
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        if (!usableLabel(labels[i], clusterCount)) continue;
        const auto c = static_cast<std::size_t>(labels[i]);
        if (usable_[c] == 0) continue;
        Accumulator& a = acc_[c];
        const double t = (static_cast<double>(cloud.x()[i]) - a.mean[0]) * a.direction[0] +
                         (static_cast<double>(cloud.y()[i]) - a.mean[1]) * a.direction[1] +
                         (static_cast<double>(cloud.z()[i]) - a.mean[2]) * a.direction[2];
        if (t < a.tMin) a.tMin = t;
        if (t > a.tMax) a.tMax = t;
    }
}

PickingLine PcaLineFitter::makeLine(const Accumulator& a, std::int32_t id,
                                    float confidence) const noexcept {
    const Eigen::Vector3d mean(a.mean[0], a.mean[1], a.mean[2]);
    const Eigen::Vector3d d(a.direction[0], a.direction[1], a.direction[2]);
    const Eigen::Vector3d p0 = mean + a.tMin * d;
    const Eigen::Vector3d p1 = mean + a.tMax * d;
    const double length = a.tMax - a.tMin;
    const double offset = static_cast<double>(params_.pickingOffset_mm) < length
                              ? static_cast<double>(params_.pickingOffset_mm)
                              : length;
    PickingLine line;
    line.clusterId = id;
    line.p0_mm = p0.cast<float>();
    line.p1_mm = p1.cast<float>();
    line.pickingPoint_mm = (p1 - offset * d).cast<float>();
    line.direction = d.cast<float>();
    line.confidence = confidence;
    line.support = a.count;
    return line;
}

Expected<PcaLineStats> PcaLineFitter::process(const PointCloud& cloud,
                                              std::span<const std::int32_t> labels,
                                              std::uint32_t clusterCount,
                                              std::span<PickingLine> lines) noexcept {
    if (acc_.empty()) {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument, "pca line: process() before configure()");
    }
    if (labels.size() < cloud.size()) {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument, "pca line: %zu labels for %zu points",
                             labels.size(), cloud.size());
    }
    if (clusterCount > acc_.size()) {
        return PICKLINE_FAIL(ErrorCode::kCapacity, "pca line: %u clusters, configured for %zu",
                             clusterCount, acc_.size());
    }
    PcaLineStats stats;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        if (labels[i] >= 0 && !usableLabel(labels[i], clusterCount)) ++stats.ignoredLabels;
    }
    accumulateMeans(cloud, labels, clusterCount);
    accumulateCovariances(cloud, labels, clusterCount);
    for (std::uint32_t c = 0; c < clusterCount; ++c) {
        usable_[c] = 0;
        if (acc_[c].count < params_.minSupport) {
            ++stats.droppedSmall;
            continue;
        }
        if (!solveDirection(acc_[c], confidence_[c])) {
            ++stats.droppedDegenerate;
            continue;
        }
        usable_[c] = 1;
    }
    accumulateExtents(cloud, labels, clusterCount);
    for (std::uint32_t c = 0; c < clusterCount; ++c) {
        if (usable_[c] == 0) continue;
        if (stats.fitted < lines.size()) {
            lines[stats.fitted++] = makeLine(acc_[c], static_cast<std::int32_t>(c), confidence_[c]);
        } else {
            ++stats.overflow;
        }
    }
    return stats;
}

}  // namespace pickline::fitting
