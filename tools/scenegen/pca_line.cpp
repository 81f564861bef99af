#include "tools/scenegen/pca_line.hpp"

#include <algorithm>

namespace pickline::scenegen {

namespace {

constexpr int kPowerIterations = 100;

}  // namespace

Line3 pcaLine(const std::vector<Vec3>& points) {
    Vec3 mean{};
    for (const Vec3& p : points) mean = mean + p;
    mean = mean * (1.0 / static_cast<double>(points.size()));
    double c[6] = {};  // xx xy xz yy yz zz
    for (const Vec3& p : points) {
        const Vec3 d = p - mean;
        c[0] += d.x * d.x;
        c[1] += d.x * d.y;
        c[2] += d.x * d.z;
        c[3] += d.y * d.y;
        c[4] += d.y * d.z;
        c[5] += d.z * d.z;
    }
    // Start from the chord between the ends: close to the answer for a twig, never orthogonal to it.
    Vec3 axis = normalised(points.back() - points.front());
    if (norm(axis) < 0.5) axis = {0.0, 1.0, 0.0};
    for (int i = 0; i < kPowerIterations; ++i) {
        const Vec3 next{c[0] * axis.x + c[1] * axis.y + c[2] * axis.z, c[1] * axis.x + c[3] * axis.y + c[4] * axis.z,
                        c[2] * axis.x + c[4] * axis.y + c[5] * axis.z};
        if (norm(next) < 1e-12) break;
        axis = normalised(next);
    }
    double tmin = 0.0, tmax = 0.0;
    for (const Vec3& p : points) {
        const double t = dot(p - mean, axis);
        tmin = std::min(tmin, t);
        tmax = std::max(tmax, t);
    }
    Line3 line{mean + axis * tmin, mean + axis * tmax};
    if (line.p1_mm.y < line.p0_mm.y) std::swap(line.p0_mm, line.p1_mm);
    return line;
}

}  // namespace pickline::scenegen
