#include "algorithms/pipelines/citrus_fruit/sphere_fit.hpp"

#include <algorithm>
#include <cmath>

namespace pickline::pipelines {

namespace {

// Solves the 4x4 system a x = b by Gaussian elimination with partial pivoting; false if singular.
bool solve4(double a[4][4], double b[4], double x[4]) noexcept {
    for (int c = 0; c < 4; ++c) {
        int p = c;
        for (int r = c + 1; r < 4; ++r)
            if (std::fabs(a[r][c]) > std::fabs(a[p][c])) p = r;
        if (!(std::fabs(a[p][c]) > 1e-12)) return false;
        if (p != c) {
            for (int k = 0; k < 4; ++k) std::swap(a[p][k], a[c][k]);
            std::swap(b[p], b[c]);
        }
        for (int r = c + 1; r < 4; ++r) {
            const double f = a[r][c] / a[c][c];
            for (int k = c; k < 4; ++k) a[r][k] -= f * a[c][k];
            b[r] -= f * b[c];
        }
    }
    for (int r = 3; r >= 0; --r) {
        double s = b[r];
        for (int k = r + 1; k < 4; ++k) s -= a[r][k] * x[k];
        x[r] = s / a[r][r];
    }
    return true;
}

struct Points {
    const float* x;
    const float* y;
    const float* z;
    std::span<const std::uint32_t> idx;
    std::span<std::uint8_t> keep;
    double origin[3];
};

// Algebraic fit in coordinates relative to the origin.
bool algebraic(const Points& p, Sphere& s) noexcept {
    double a[4][4] = {};
    double b[4] = {};
    std::uint32_t n = 0;
    for (std::size_t k = 0; k < p.idx.size(); ++k) {
        if (!p.keep[k]) continue;
        const std::uint32_t i = p.idx[k];
        const double px = static_cast<double>(p.x[i]) - p.origin[0];
        const double py = static_cast<double>(p.y[i]) - p.origin[1];
        const double pz = static_cast<double>(p.z[i]) - p.origin[2];
        const double row[4] = {2.0 * px, 2.0 * py, 2.0 * pz, 1.0};
        const double rhs = px * px + py * py + pz * pz;
        for (int r = 0; r < 4; ++r) {
            for (int c = 0; c < 4; ++c) a[r][c] += row[r] * row[c];
            b[r] += row[r] * rhs;
        }
        ++n;
    }
    if (n < 4) return false;
    double sol[4];
    if (!solve4(a, b, sol)) return false;
    const double r2 = sol[3] + sol[0] * sol[0] + sol[1] * sol[1] + sol[2] * sol[2];
    if (!(r2 > 0.0)) return false;
    s.centre[0] = sol[0];
    s.centre[1] = sol[1];
    s.centre[2] = sol[2];
    s.radius = std::sqrt(r2);
    return true;
}

// Gauss-Newton on r_i = |p_i - c| - R.
bool geometric(const Points& p, int iterations, Sphere& s) noexcept {
    for (int it = 0; it < iterations; ++it) {
        double a[4][4] = {};
        double b[4] = {};
        for (std::size_t k = 0; k < p.idx.size(); ++k) {
            if (!p.keep[k]) continue;
            const std::uint32_t i = p.idx[k];
            const double dx = static_cast<double>(p.x[i]) - p.origin[0] - s.centre[0];
            const double dy = static_cast<double>(p.y[i]) - p.origin[1] - s.centre[1];
            const double dz = static_cast<double>(p.z[i]) - p.origin[2] - s.centre[2];
            const double d = std::sqrt(dx * dx + dy * dy + dz * dz);
            if (!(d > 1e-9)) continue;
            const double res = d - s.radius;
            const double j[4] = {-dx / d, -dy / d, -dz / d, -1.0};
            for (int r = 0; r < 4; ++r) {
                for (int c = 0; c < 4; ++c) a[r][c] += j[r] * j[c];
                b[r] -= j[r] * res;
            }
        }
        double step[4];
        if (!solve4(a, b, step)) return false;
        s.centre[0] += step[0];
        s.centre[1] += step[1];
        s.centre[2] += step[2];
        s.radius += step[3];
        if (std::fabs(step[0]) + std::fabs(step[1]) + std::fabs(step[2]) + std::fabs(step[3]) < 1e-6) break;
    }
    return s.radius > 0.0;
}

}  // namespace

bool fitSphere(const float* x, const float* y, const float* z, std::span<const std::uint32_t> idx,
               const SphereFitParams& params, std::span<double> scratch, std::span<std::uint8_t> keep,
               Sphere& out) noexcept {
    const std::size_t n = idx.size();
    if (n < 4 || scratch.size() < n || keep.size() < n) return false;
    Points p{x, y, z, idx, keep, {0.0, 0.0, 0.0}};
    for (std::size_t k = 0; k < n; ++k) {
        p.origin[0] += static_cast<double>(x[idx[k]]);
        p.origin[1] += static_cast<double>(y[idx[k]]);
        p.origin[2] += static_cast<double>(z[idx[k]]);
    }
    for (double& o : p.origin) o /= static_cast<double>(n);
    // The camera sees the near half of a fruit: points more than maxBehind_mm behind the
    // cluster's median depth are flying pixels or background, not its surface.
    for (std::size_t k = 0; k < n; ++k) scratch[k] = static_cast<double>(z[idx[k]]);
    std::nth_element(scratch.data(), scratch.data() + n / 2, scratch.data() + n);
    const double farZ = scratch[n / 2] + params.maxBehind_mm;
    std::uint32_t front = 0;
    for (std::size_t k = 0; k < n; ++k) {
        keep[k] = static_cast<double>(z[idx[k]]) <= farZ ? 1 : 0;
        front += keep[k];
    }
    if (front < 4) return false;
    Sphere s;
    if (!algebraic(p, s) || !geometric(p, params.iterations, s)) return false;
    // Trimming rounds: drop the points far from the current sphere, refit from the algebraic
    // start on the rest (a fit pulled away by outliers does not trap the next round).
    std::uint32_t inliers = front;
    for (int round = 0; round < params.rounds; ++round) {
        for (std::size_t k = 0; k < n; ++k) {
            const std::uint32_t i = idx[k];
            const double dx = static_cast<double>(x[i]) - p.origin[0] - s.centre[0];
            const double dy = static_cast<double>(y[i]) - p.origin[1] - s.centre[1];
            const double dz = static_cast<double>(z[i]) - p.origin[2] - s.centre[2];
            scratch[k] = std::fabs(std::sqrt(dx * dx + dy * dy + dz * dz) - s.radius);
        }
        // Residuals of this round kept in `keep`'s order: recompute after the median.
        double* r = scratch.data();
        std::nth_element(r, r + n / 2, r + n);
        const double cut = std::max(params.minTrim_mm, params.trimFactor * r[n / 2]);
        std::uint32_t kept = 0;
        for (std::size_t k = 0; k < n; ++k) {
            const std::uint32_t i = idx[k];
            const double dx = static_cast<double>(x[i]) - p.origin[0] - s.centre[0];
            const double dy = static_cast<double>(y[i]) - p.origin[1] - s.centre[1];
            const double dz = static_cast<double>(z[i]) - p.origin[2] - s.centre[2];
            const bool in = std::fabs(std::sqrt(dx * dx + dy * dy + dz * dz) - s.radius) <= cut;
            keep[k] = in ? 1 : 0;
            kept += in ? 1u : 0u;
        }
        if (kept < 4) return false;
        const bool same = kept == inliers;
        inliers = kept;
        Sphere next;
        if (!algebraic(p, next) || !geometric(p, params.iterations, next)) return false;
        s = next;
        if (same) break;
    }
    double sum2 = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
        if (!keep[k]) continue;
        const std::uint32_t i = idx[k];
        const double dx = static_cast<double>(x[i]) - p.origin[0] - s.centre[0];
        const double dy = static_cast<double>(y[i]) - p.origin[1] - s.centre[1];
        const double dz = static_cast<double>(z[i]) - p.origin[2] - s.centre[2];
        const double res = std::sqrt(dx * dx + dy * dy + dz * dz) - s.radius;
        sum2 += res * res;
    }
    out.centre[0] = s.centre[0] + p.origin[0];
    out.centre[1] = s.centre[1] + p.origin[1];
    out.centre[2] = s.centre[2] + p.origin[2];
    out.radius = s.radius;
    out.inliers = inliers;
    out.rms_mm = std::sqrt(sum2 / inliers);
    return std::isfinite(out.radius);
}

}  // namespace pickline::pipelines
