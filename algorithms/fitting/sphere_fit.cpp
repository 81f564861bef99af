#include "algorithms/fitting/sphere_fit.hpp"

#include <cmath>

namespace pickline::fitting {

namespace {

// Solves the 4x4 system a x = b in place by Gaussian elimination with partial pivoting. False
// when a pivot is below `tiny` times the largest entry of its column at the start (singular).
bool solve4(double a[4][4], double b[4], double x[4]) noexcept {
    double scale = 0.0;
    for (int r = 0; r < 4; ++r) {
        for (int c = 0; c < 4; ++c) scale = std::fmax(scale, std::fabs(a[r][c]));
    }
    if (!(scale > 0.0) || !std::isfinite(scale)) return false;
    const double tiny = scale * 1e-12;
    for (int k = 0; k < 4; ++k) {
        int pivot = k;
        for (int r = k + 1; r < 4; ++r) {
            if (std::fabs(a[r][k]) > std::fabs(a[pivot][k])) pivot = r;
        }
        if (!(std::fabs(a[pivot][k]) > tiny)) return false;
        if (pivot != k) {
            for (int c = 0; c < 4; ++c) {
                const double t = a[k][c];
                a[k][c] = a[pivot][c];
                a[pivot][c] = t;
            }
            const double t = b[k];
            b[k] = b[pivot];
            b[pivot] = t;
        }
        for (int r = k + 1; r < 4; ++r) {
            const double f = a[r][k] / a[k][k];
            for (int c = k; c < 4; ++c) a[r][c] -= f * a[k][c];
            b[r] -= f * b[k];
        }
    }
    for (int k = 3; k >= 0; --k) {
        double s = b[k];
        for (int c = k + 1; c < 4; ++c) s -= a[k][c] * x[c];
        x[k] = s / a[k][k];
    }
    return true;
}

// Unknowns (cx, cy, cz, d) of |u|^2 = 2 c.u + d, u relative to `origin`.
bool sphereFromSolution(const double s[4], const Eigen::Vector3d& origin, Sphere& out) noexcept {
    const double r2 = s[3] + s[0] * s[0] + s[1] * s[1] + s[2] * s[2];
    if (!(r2 > 0.0) || !std::isfinite(r2)) return false;
    out.centre_mm = origin + Eigen::Vector3d(s[0], s[1], s[2]);
    out.radius_mm = std::sqrt(r2);
    return true;
}

double surfaceDistance(const Eigen::Vector3d& p, const Sphere& s) noexcept {
    return std::fabs((p - s.centre_mm).norm() - s.radius_mm);
}

}  // namespace

Eigen::Vector3d meanCentre(const PointSubset& points) noexcept {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    const std::size_t n = points.index.size();
    for (std::size_t k = 0; k < n; ++k) sum += points.at(k);
    return n > 0 ? Eigen::Vector3d(sum / static_cast<double>(n)) : sum;
}

Expected<Sphere> fitSphereLeastSquares(const PointSubset& points) noexcept {
    const std::size_t n = points.index.size();
    if (n < 4) {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument, "sphere fit: %zu points, needs 4", n);
    }
    const Eigen::Vector3d origin = meanCentre(points);
    // Normal equations of rows [2u, 1] . (c, d) = |u|^2.
    double ata[4][4] = {};
    double atb[4] = {};
    for (std::size_t k = 0; k < n; ++k) {
        const Eigen::Vector3d u = points.at(k) - origin;
        const double row[4] = {2.0 * u.x(), 2.0 * u.y(), 2.0 * u.z(), 1.0};
        const double rhs = u.x() * u.x() + u.y() * u.y() + u.z() * u.z();
        for (int r = 0; r < 4; ++r) {
            for (int c = r; c < 4; ++c) ata[r][c] += row[r] * row[c];
            atb[r] += row[r] * rhs;
        }
    }
    for (int r = 1; r < 4; ++r) {
        for (int c = 0; c < r; ++c) ata[r][c] = ata[c][r];
    }
    double s[4] = {};
    Sphere sphere;
    if (!solve4(ata, atb, s) || !sphereFromSolution(s, origin, sphere)) {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument,
                             "sphere fit: %zu points fix no sphere (coplanar or collinear)", n);
    }
    return sphere;
}

double sphereInlierShare(const PointSubset& points, const Sphere& sphere, double threshold_mm) noexcept {
    const std::size_t n = points.index.size();
    if (n == 0) return 0.0;
    std::size_t inside = 0;
    for (std::size_t k = 0; k < n; ++k) inside += surfaceDistance(points.at(k), sphere) <= threshold_mm ? 1u : 0u;
    return static_cast<double>(inside) / static_cast<double>(n);
}

Status RansacSphere::configure(const RansacSphereParams& params, Arena& arena) noexcept {
    if (params.iterations == 0) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange, "ransac sphere: iterations must be at least 1");
    }
    if (!(params.inlierThreshold_mm > 0.0) || !(params.minRadius_mm >= 0.0) ||
        !(params.maxRadius_mm > params.minRadius_mm) || !std::isfinite(params.maxRadius_mm)) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange,
                             "ransac sphere: threshold %g mm must be positive and radius limits "
                             "%g..%g mm increasing",
                             params.inlierThreshold_mm, params.minRadius_mm, params.maxRadius_mm);
    }
    if (params.maxPoints == 0) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange, "ransac sphere: capacity must be at least 1");
    }
    params_ = params;
    auto inliers = arena.allocate<std::uint32_t>(params.maxPoints, "ransac_sphere.inliers");
    if (!inliers) return std::unexpected(inliers.error());
    inliers_ = *inliers;
    return {};
}

std::uint32_t RansacSphere::countInliers(const PointSubset& points, const Sphere& s) const noexcept {
    std::uint32_t count = 0;
    for (std::size_t k = 0; k < points.index.size(); ++k) {
        count += surfaceDistance(points.at(k), s) <= params_.inlierThreshold_mm ? 1u : 0u;
    }
    return count;
}

Expected<RansacSphereResult> RansacSphere::fit(const PointSubset& points, Random& random) noexcept {
    const std::size_t n = points.index.size();
    if (n > params_.maxPoints) {
        return PICKLINE_FAIL(ErrorCode::kCapacity, "ransac sphere: %zu points, capacity %zu", n,
                             params_.maxPoints);
    }
    if (n < 4) {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument, "ransac sphere: %zu points, needs 4", n);
    }
    const auto count = static_cast<std::uint32_t>(n);
    RansacSphereResult result;
    Sphere best;
    std::uint32_t bestInliers = 0;
    for (std::uint32_t it = 0; it < params_.iterations; ++it) {
        std::uint32_t pick[4];
        for (int j = 0; j < 4; ++j) {
            bool repeated = true;
            while (repeated) {
                pick[j] = random.below(count);
                repeated = false;
                for (int k = 0; k < j; ++k) repeated = repeated || pick[k] == pick[j];
            }
        }
        const Eigen::Vector3d origin = points.at(pick[0]);
        double a[4][4];
        double b[4];
        for (int r = 0; r < 4; ++r) {
            const Eigen::Vector3d u = points.at(pick[r]) - origin;
            a[r][0] = 2.0 * u.x();
            a[r][1] = 2.0 * u.y();
            a[r][2] = 2.0 * u.z();
            a[r][3] = 1.0;
            b[r] = u.x() * u.x() + u.y() * u.y() + u.z() * u.z();
        }
        double s[4] = {};
        Sphere candidate;
        if (!solve4(a, b, s) || !sphereFromSolution(s, origin, candidate)) continue;
        if (candidate.radius_mm < params_.minRadius_mm || candidate.radius_mm > params_.maxRadius_mm) continue;
        ++result.candidates;
        const std::uint32_t inliers = countInliers(points, candidate);
        if (inliers > bestInliers) {
            bestInliers = inliers;
            best = candidate;
        }
    }
    if (bestInliers < 4) {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument,
                             "ransac sphere: no candidate within %g..%g mm in %u iterations",
                             params_.minRadius_mm, params_.maxRadius_mm, params_.iterations);
    }
    std::uint32_t m = 0;
    for (std::size_t k = 0; k < n; ++k) {
        if (surfaceDistance(points.at(k), best) <= params_.inlierThreshold_mm) inliers_[m++] = points.index[k];
    }
    const PointSubset inlierPoints{points.x, points.y, points.z, inliers_.first(m)};
    auto refit = fitSphereLeastSquares(inlierPoints);
    if (refit && refit->radius_mm >= params_.minRadius_mm && refit->radius_mm <= params_.maxRadius_mm) {
        best = *refit;
    }
    result.sphere = best;
    result.inliers = countInliers(points, best);
    return result;
}

}  // namespace pickline::fitting
