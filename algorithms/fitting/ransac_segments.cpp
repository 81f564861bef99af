#include "algorithms/fitting/ransac_segments.hpp"

#include <cmath>

#include "algorithms/fitting/jacobi_eigen.hpp"

namespace pickline::fitting {

namespace {

// Points are counted in blocks; between blocks the count is compared with what is still possible.
constexpr std::uint32_t kBlock = 256;

inline float lineDistance2(float px, float py, float pz, float ax, float ay, float az, float tx,
                           float ty, float tz) noexcept {
    const float dx = px - ax;
    const float dy = py - ay;
    const float dz = pz - az;
    const float cx = dy * tz - dz * ty;
    const float cy = dz * tx - dx * tz;
    const float cz = dx * ty - dy * tx;
    return cx * cx + cy * cy + cz * cz;
}

}  // namespace

std::uint32_t RansacSegments::iterationsNeeded(std::uint32_t best, std::uint32_t n,
                                               std::uint32_t limit) const noexcept {
    if (!(params_.confidence > 0.0)) return limit;
    // Smallest k with (1 - w^2)^k <= 1 - confidence, w = best / n: the chance that k two-point
    // draws all missed a line with this many inliers. Repeated products, no log, so the count is
    // the same on every machine.
    const double w = static_cast<double>(best) / static_cast<double>(n);
    const double miss = 1.0 - w * w;
    const double allowed = 1.0 - params_.confidence;
    double p = 1.0;
    std::uint32_t k = 0;
    while (p > allowed && k < limit) {
        p *= miss;
        ++k;
    }
    return k;
}

Eigen::Vector3d Segment3::nearestOnSegment(const Eigen::Vector3d& q) const noexcept {
    const double length = (p1_mm - p0_mm).dot(direction);
    double t = (q - p0_mm).dot(direction);
    if (t < 0.0) t = 0.0;
    if (t > length) t = length;
    return p0_mm + t * direction;
}

Eigen::Vector3d Segment3::nearestOnLine(const Eigen::Vector3d& q) const noexcept {
    return p0_mm + (q - p0_mm).dot(direction) * direction;
}

Status RansacSegments::configure(const RansacSegmentsParams& params, Arena& arena) noexcept {
    if (!(params.inlierThreshold_mm > 0.0f) || !std::isfinite(params.inlierThreshold_mm)) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange, "ransac segments: threshold %g mm must be positive",
                             static_cast<double>(params.inlierThreshold_mm));
    }
    if (params.iterations == 0 || params.minInliers < 2) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange,
                             "ransac segments: %u iterations and %u min inliers (need >= 1 and >= 2)",
                             params.iterations, params.minInliers);
    }
    if (!(params.confidence >= 0.0) || !(params.confidence < 1.0)) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange,
                             "ransac segments: confidence %g must be in [0, 1) (0: all iterations)",
                             params.confidence);
    }
    if (!(params.maxGap_mm >= 0.0f) || !std::isfinite(params.maxGap_mm)) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange, "ransac segments: gap %g mm must be 0 or positive",
                             static_cast<double>(params.maxGap_mm));
    }
    if (params.maxPoints == 0 || params.maxPoints >= 0x7FFFFFFFu || params.maxSegments == 0) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange,
                             "ransac segments: capacities %zu points, %zu segments out of range",
                             params.maxPoints, params.maxSegments);
    }
    const double upNorm = params.up.norm();
    if (!(std::isfinite(upNorm) && upNorm > 0.0)) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange, "ransac segments: the up vector must be non-zero");
    }
    params_ = params;
    up_ = params.up / upNorm;
    threshold2_ = params.inlierThreshold_mm * params.inlierThreshold_mm;
    auto x = arena.allocate<float>(params.maxPoints, "ransac_segments.x");
    if (!x) return std::unexpected(x.error());
    auto y = arena.allocate<float>(params.maxPoints, "ransac_segments.y");
    if (!y) return std::unexpected(y.error());
    auto z = arena.allocate<float>(params.maxPoints, "ransac_segments.z");
    if (!z) return std::unexpected(z.error());
    auto index = arena.allocate<std::uint32_t>(params.maxPoints, "ransac_segments.index");
    if (!index) return std::unexpected(index.error());
    auto inlier = arena.allocate<std::uint8_t>(params.maxPoints, "ransac_segments.inlier");
    if (!inlier) return std::unexpected(inlier.error());
    auto bins = arena.allocate<std::uint32_t>(params.maxPoints + 1, "ransac_segments.bins");
    if (!bins) return std::unexpected(bins.error());
    bins_ = *bins;
    x_ = *x;
    y_ = *y;
    z_ = *z;
    index_ = *index;
    inlier_ = *inlier;
    return {};
}

std::uint32_t RansacSegments::countInliers(std::uint32_t n, float ax, float ay, float az, float tx,
                                           float ty, float tz, std::uint32_t best,
                                           std::uint64_t& tests) const noexcept {
    const float* xs = x_.data();
    const float* ys = y_.data();
    const float* zs = z_.data();
    const float thr2 = threshold2_;
    std::uint32_t count = 0;
    for (std::uint32_t start = 0; start < n; start += kBlock) {
        const std::uint32_t end = n - start < kBlock ? n : start + kBlock;
        std::uint32_t c = 0;
        for (std::uint32_t i = start; i < end; ++i) {
            c += lineDistance2(xs[i], ys[i], zs[i], ax, ay, az, tx, ty, tz) <= thr2 ? 1u : 0u;
        }
        count += c;
        tests += end - start;
        // Cannot beat the best any more: the exact count no longer matters.
        if (count + (n - end) <= best) return count;
    }
    return count;
}

bool RansacSegments::inlierExtent(std::uint32_t n, const Eigen::Vector3d& origin,
                                  const Eigen::Vector3d& direction, double& tMin,
                                  double& tMax) const noexcept {
    bool first = true;
    for (std::uint32_t i = 0; i < n; ++i) {
        if (inlier_[i] == 0) continue;
        const double t = projection(i, origin, direction);
        if (first || t < tMin) tMin = t;
        if (first || t > tMax) tMax = t;
        first = false;
    }
    return !first;
}

void RansacSegments::keepLargestRun(std::uint32_t n, const Eigen::Vector3d& origin,
                                    const Eigen::Vector3d& direction) noexcept {
    double tMin = 0.0;
    double tMax = 0.0;
    if (!inlierExtent(n, origin, direction, tMin, tMax)) return;
    // Bins maxGap_mm wide, or wider when the extent needs more bins than there is room for.
    const double gap = static_cast<double>(params_.maxGap_mm);
    const double span = tMax - tMin;
    const std::size_t room = bins_.size();
    std::size_t count = static_cast<std::size_t>(span / gap) + 1;
    double width = gap;
    if (count > room) {
        count = room;
        width = span / static_cast<double>(room - 1);
    }
    for (std::size_t b = 0; b < count; ++b) bins_[b] = 0;
    const auto binOf = [&](double t) noexcept {
        const auto b = static_cast<std::size_t>((t - tMin) / width);
        return b < count ? b : count - 1;
    };
    for (std::uint32_t i = 0; i < n; ++i) {
        if (inlier_[i] != 0) ++bins_[binOf(projection(i, origin, direction))];
    }
    // The run of occupied bins with the most inliers; the first one on a tie.
    std::size_t bestBegin = 0, bestEnd = 0, runBegin = 0;
    std::uint64_t best = 0, run = 0;
    for (std::size_t b = 0; b < count; ++b) {
        if (bins_[b] == 0) {
            run = 0;
            continue;
        }
        if (run == 0) runBegin = b;
        run += bins_[b];
        if (run > best) {
            best = run;
            bestBegin = runBegin;
            bestEnd = b;
        }
    }
    for (std::uint32_t i = 0; i < n; ++i) {
        if (inlier_[i] == 0) continue;
        const std::size_t b = binOf(projection(i, origin, direction));
        if (b < bestBegin || b > bestEnd) inlier_[i] = 0;
    }
}

Segment3 RansacSegments::makeSegment(std::uint32_t n, float ax, float ay, float az, float tx,
                                     float ty, float tz) noexcept {
    Eigen::Vector3d origin(static_cast<double>(ax), static_cast<double>(ay), static_cast<double>(az));
    Eigen::Vector3d direction(static_cast<double>(tx), static_cast<double>(ty), static_cast<double>(tz));
    for (std::uint32_t i = 0; i < n; ++i) {
        inlier_[i] = lineDistance2(x_[i], y_[i], z_[i], ax, ay, az, tx, ty, tz) <= threshold2_ ? 1 : 0;
    }
    if (params_.maxGap_mm > 0.0f) keepLargestRun(n, origin, direction);
    // The kept inliers' mean and (for the refit) covariance in double.
    double sum[3] = {0.0, 0.0, 0.0};
    std::uint32_t m = 0;
    for (std::uint32_t i = 0; i < n; ++i) {
        if (inlier_[i] == 0) continue;
        sum[0] += static_cast<double>(x_[i]);
        sum[1] += static_cast<double>(y_[i]);
        sum[2] += static_cast<double>(z_[i]);
        ++m;
    }
    if (params_.refit && m >= 2) {
        const Eigen::Vector3d mean(sum[0] / m, sum[1] / m, sum[2] / m);
        Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
        for (std::uint32_t i = 0; i < n; ++i) {
            if (inlier_[i] == 0) continue;
            const Eigen::Vector3d d(static_cast<double>(x_[i]) - mean.x(),
                                    static_cast<double>(y_[i]) - mean.y(),
                                    static_cast<double>(z_[i]) - mean.z());
            for (int r = 0; r < 3; ++r) {
                for (int c = r; c < 3; ++c) cov(r, c) += d(r) * d(c);
            }
        }
        const SymmetricEigen3 e = jacobiEigen3(cov);
        if (e.values(0) > 0.0) {
            origin = mean;
            direction = e.vectors.col(0).normalized();
        }
    }
    direction.normalize();
    if (direction.dot(up_) < 0.0) direction = -direction;
    double tMin = 0.0;
    double tMax = 0.0;
    inlierExtent(n, origin, direction, tMin, tMax);
    Segment3 s;
    s.p0_mm = origin + tMin * direction;
    s.p1_mm = origin + tMax * direction;
    s.direction = direction;
    s.inliers = m;
    return s;
}

std::uint32_t RansacSegments::removeInliers(std::uint32_t n, std::int32_t segment,
                                            std::span<std::int32_t> labels) noexcept {
    std::uint32_t kept = 0;
    for (std::uint32_t i = 0; i < n; ++i) {
        if (inlier_[i] != 0) {
            if (!labels.empty()) labels[index_[i]] = segment;
            continue;
        }
        x_[kept] = x_[i];
        y_[kept] = y_[i];
        z_[kept] = z_[i];
        index_[kept] = index_[i];
        ++kept;
    }
    return kept;
}

Expected<RansacSegmentsResult> RansacSegments::detect(const PointCloud& cloud, Random& random,
                                                      std::span<Segment3> out,
                                                      std::span<std::int32_t> labels) noexcept {
    const std::size_t total = cloud.size();
    if (total > params_.maxPoints) {
        return PICKLINE_FAIL(ErrorCode::kCapacity, "ransac segments: %zu points, capacity %zu", total,
                             params_.maxPoints);
    }
    if (!labels.empty() && labels.size() < total) {
        return PICKLINE_FAIL(ErrorCode::kCapacity, "ransac segments: %zu labels for %zu points",
                             labels.size(), total);
    }
    for (std::size_t i = 0; i < total; ++i) {
        x_[i] = cloud.x()[i];
        y_[i] = cloud.y()[i];
        z_[i] = cloud.z()[i];
        index_[i] = static_cast<std::uint32_t>(i);
        if (!labels.empty()) labels[i] = -1;
    }
    RansacSegmentsResult result;
    auto n = static_cast<std::uint32_t>(total);
    const std::size_t capacity = out.size() < params_.maxSegments ? out.size() : params_.maxSegments;
    while (n > params_.minInliers) {
        std::uint32_t best = 0;
        float bx = 0.0f, by = 0.0f, bz = 0.0f, btx = 0.0f, bty = 0.0f, btz = 0.0f;
        std::uint32_t limit = params_.iterations;
        std::uint32_t it = 0;
        for (; it < limit; ++it) {
            const std::uint32_t i1 = random.below(n);
            const std::uint32_t i2 = random.below(n);
            const float dx = x_[i1] - x_[i2];
            const float dy = y_[i1] - y_[i2];
            const float dz = z_[i1] - z_[i2];
            const float length = std::sqrt(dx * dx + dy * dy + dz * dz);
            if (!(length > 0.0f)) continue;  // the same point twice: no line
            const float tx = dx / length;
            const float ty = dy / length;
            const float tz = dz / length;
            const std::uint32_t c =
                countInliers(n, x_[i1], y_[i1], z_[i1], tx, ty, tz, best, result.distanceTests);
            if (c > best) {
                best = c;
                bx = x_[i1];
                by = y_[i1];
                bz = z_[i1];
                btx = tx;
                bty = ty;
                btz = tz;
                limit = iterationsNeeded(best, n, limit);
            }
        }
        result.candidates += it;
        if (best <= params_.minInliers) break;
        if (result.segments == capacity) {
            ++result.overflow;  // the output is full: the rest stays undetected
            break;
        }
        const Segment3 segment = makeSegment(n, bx, by, bz, btx, bty, btz);
        // The best line's largest gap-free run is too short: no segment left to find (Step 2).
        if (segment.inliers <= params_.minInliers) break;
        const auto id = static_cast<std::int32_t>(result.segments);
        out[result.segments++] = segment;
        n = removeInliers(n, id, labels);
    }
    result.pointsLeft = n;
    return result;
}

}  // namespace pickline::fitting
