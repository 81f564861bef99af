#include "algorithms/pipelines/citrus_fruit/viewpoint_histograms.hpp"

#include <algorithm>
#include <cmath>

namespace pickline::pipelines {

namespace {

constexpr double kPi = 3.14159265358979323846;

int bin3(double v, double lo, double hi) noexcept {
    const int b = static_cast<int>(std::floor((v - lo) / (hi - lo) * 3.0));
    return std::clamp(b, 0, 2);
}

}  // namespace

bool organisedNormal(const registration::XyzPlanes& xyz, std::uint32_t pixel, const NormalParams& params,
                     float n[3]) noexcept {
    const int w = xyz.width();
    const int u = static_cast<int>(pixel % static_cast<std::uint32_t>(w));
    const int v = static_cast<int>(pixel / static_cast<std::uint32_t>(w));
    const int s = params.stride;
    if (u - s < 0 || u + s >= w || v - s < 0 || v + s >= xyz.height()) return false;
    const float zc = xyz.z_mm.row(v)[u];
    const int us[4] = {u + s, u - s, u, u};
    const int vs[4] = {v, v, v + s, v - s};
    float p[4][3];
    for (int k = 0; k < 4; ++k) {
        const float z = xyz.z_mm.row(vs[k])[us[k]];
        if (!registration::hasDepth(z) || std::fabs(z - zc) > params.maxDepthStep_mm) return false;
        p[k][0] = xyz.x_mm.row(vs[k])[us[k]];
        p[k][1] = xyz.y_mm.row(vs[k])[us[k]];
        p[k][2] = z;
    }
    const double a[3] = {static_cast<double>(p[0][0] - p[1][0]), static_cast<double>(p[0][1] - p[1][1]),
                         static_cast<double>(p[0][2] - p[1][2])};
    const double b[3] = {static_cast<double>(p[2][0] - p[3][0]), static_cast<double>(p[2][1] - p[3][1]),
                         static_cast<double>(p[2][2] - p[3][2])};
    double c[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
    const double len = std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
    if (!(len > 1e-9)) return false;
    // Face the camera: the normal points against the ray to the point.
    const double toPoint = c[0] * static_cast<double>(xyz.x_mm.row(v)[u]) +
                           c[1] * static_cast<double>(xyz.y_mm.row(v)[u]) + c[2] * static_cast<double>(zc);
    const double sign = toPoint > 0.0 ? -1.0 : 1.0;
    for (int k = 0; k < 3; ++k) n[k] = static_cast<float>(sign * c[k] / len);
    return true;
}

std::uint32_t viewpointHistograms(const PointCloud& cloud, std::span<const std::uint32_t> idx,
                                  const registration::XyzPlanes& xyz, const NormalParams& params,
                                  std::span<float, ViewpointHistograms::kSize> out) noexcept {
    std::fill(out.begin(), out.end(), 0.0f);
    const float* x = cloud.x();
    const float* y = cloud.y();
    const float* z = cloud.z();
    const std::uint32_t* pixel = cloud.pixel();
    // Centroid and mean normal.
    double c[3] = {0.0, 0.0, 0.0};
    double u[3] = {0.0, 0.0, 0.0};
    std::uint32_t withNormal = 0;
    for (const std::uint32_t i : idx) {
        c[0] += static_cast<double>(x[i]);
        c[1] += static_cast<double>(y[i]);
        c[2] += static_cast<double>(z[i]);
        float n[3];
        if (!organisedNormal(xyz, pixel[i], params, n)) continue;
        for (int k = 0; k < 3; ++k) u[k] += static_cast<double>(n[k]);
        ++withNormal;
    }
    if (withNormal == 0 || idx.empty()) return 0;
    for (double& v : c) v /= static_cast<double>(idx.size());
    const double ulen = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    if (!(ulen > 1e-9)) return 0;
    for (double& v : u) v /= ulen;
    const double clen = std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
    if (!(clen > 1e-9)) return 0;
    const double view[3] = {-c[0] / clen, -c[1] / clen, -c[2] / clen};
    float* va = out.data();
    float* pairs = out.data() + ViewpointHistograms::kViewpointBins;
    std::uint32_t used = 0;
    for (const std::uint32_t i : idx) {
        float nf[3];
        if (!organisedNormal(xyz, pixel[i], params, nf)) continue;
        const double n[3] = {static_cast<double>(nf[0]), static_cast<double>(nf[1]), static_cast<double>(nf[2])};
        ++used;
        const double cosView = std::clamp(n[0] * view[0] + n[1] * view[1] + n[2] * view[2], -1.0, 1.0);
        const double angle_deg = std::acos(cosView) * 180.0 / kPi;
        const int vb = std::min(static_cast<int>(angle_deg / 7.5), ViewpointHistograms::kViewpointBins - 1);
        va[vb] += 1.0f;
        double d[3] = {static_cast<double>(x[i]) - c[0], static_cast<double>(y[i]) - c[1],
                       static_cast<double>(z[i]) - c[2]};
        const double dist = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        double alpha = 0.0, phi = 0.0, theta = 0.0;
        if (dist > 1e-6) {
            for (double& v : d) v /= dist;
            double vv[3] = {u[1] * d[2] - u[2] * d[1], u[2] * d[0] - u[0] * d[2], u[0] * d[1] - u[1] * d[0]};
            const double vlen = std::sqrt(vv[0] * vv[0] + vv[1] * vv[1] + vv[2] * vv[2]);
            if (vlen > 1e-9) {
                for (double& v : vv) v /= vlen;
                const double w[3] = {u[1] * vv[2] - u[2] * vv[1], u[2] * vv[0] - u[0] * vv[2],
                                     u[0] * vv[1] - u[1] * vv[0]};
                alpha = vv[0] * n[0] + vv[1] * n[1] + vv[2] * n[2];
                phi = u[0] * d[0] + u[1] * d[1] + u[2] * d[2];
                theta = std::atan2(w[0] * n[0] + w[1] * n[1] + w[2] * n[2], u[0] * n[0] + u[1] * n[1] + u[2] * n[2]);
            }
        }
        pairs[bin3(alpha, -1.0, 1.0) * 9 + bin3(phi, -1.0, 1.0) * 3 + bin3(theta, -kPi, kPi)] += 1.0f;
    }
    const float inv = 1.0f / static_cast<float>(used);
    for (float& v : out) v *= inv;
    return used;
}

}  // namespace pickline::pipelines
