#include "tools/scenegen/ray_caster.hpp"

#include <algorithm>
#include <cmath>

namespace pickline::scenegen {

void SurfaceBuffer::reset(int w, int h) {
    width = w;
    height = h;
    const auto n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
    z_mm.assign(n, kNoHit);
    object.assign(n, 0);
    material.assign(n, -1);
    normal.assign(n, Vec3{});
    aux_mm.assign(n, 0.0);
}

Vec3 pixelRay(const CameraModel& camera, double u, double v) noexcept {
    const Intrinsics& k = camera.intrinsics;
    return normalised(Vec3{(u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0});
}

namespace {

constexpr double kNear_mm = 1.0;

struct PixelBox {
    int u0 = 0;
    int v0 = 0;
    int u1 = -1;  // inclusive; u1 < u0 means empty
    int v1 = -1;
};

// Screen box of the axis-aligned 3D box [lo, hi]: the projections of its corners bound it.
PixelBox screenBox(const CameraModel& camera, Vec3 lo, Vec3 hi) {
    PixelBox box;
    if (hi.z <= kNear_mm) return box;
    const Intrinsics& k = camera.intrinsics;
    if (lo.z <= kNear_mm) {
        box = {0, 0, k.width - 1, k.height - 1};  // straddles the camera plane: scan everything
        return box;
    }
    double umin = 1e300, umax = -1e300, vmin = 1e300, vmax = -1e300;
    for (int c = 0; c < 8; ++c) {
        const Vec3 p{(c & 1) ? hi.x : lo.x, (c & 2) ? hi.y : lo.y, (c & 4) ? hi.z : lo.z};
        const double u = k.fx * p.x / p.z + k.cx;
        const double v = k.fy * p.y / p.z + k.cy;
        umin = std::min(umin, u);
        umax = std::max(umax, u);
        vmin = std::min(vmin, v);
        vmax = std::max(vmax, v);
    }
    box.u0 = static_cast<int>(std::max(0.0, std::floor(umin)));
    box.v0 = static_cast<int>(std::max(0.0, std::floor(vmin)));
    box.u1 = static_cast<int>(std::min(static_cast<double>(k.width - 1), std::ceil(umax)));
    box.v1 = static_cast<int>(std::min(static_cast<double>(k.height - 1), std::ceil(vmax)));
    return box;
}

struct HitResult {
    double t = 0.0;   // along the unit ray
    Vec3 normal;
    double aux_mm = 0.0;
};

bool hitSphere(Vec3 d, Vec3 c, double r, HitResult& hit) {
    const double b = dot(d, c);
    const double disc = b * b - (dot(c, c) - r * r);
    if (disc < 0.0) return false;
    const double t = b - std::sqrt(disc);
    if (t <= kNear_mm) return false;
    hit.t = t;
    hit.normal = (d * t - c) * (1.0 / r);
    hit.aux_mm = r;
    return true;
}

// Ray from the origin along unit d against the capsule a-b of radius r: the infinite cylinder
// clipped to the segment, else the nearer end sphere.
bool hitCapsule(Vec3 d, Vec3 a, Vec3 b, double r, HitResult& hit) {
    const Vec3 ba = b - a;
    const Vec3 oa = -a;
    const double baba = dot(ba, ba);
    const double bard = dot(ba, d);
    const double baoa = dot(ba, oa);
    const double rdoa = dot(d, oa);
    const double oaoa = dot(oa, oa);
    const double qa = baba - bard * bard;
    const double qb = baba * rdoa - baoa * bard;
    const double qc = baba * oaoa - baoa * baoa - r * r * baba;
    const double h = qb * qb - qa * qc;
    if (h < 0.0 || baba <= 0.0) return false;
    if (qa > 1e-12) {
        const double t = (-qb - std::sqrt(h)) / qa;
        const double y = baoa + t * bard;
        if (y > 0.0 && y < baba && t > kNear_mm) {
            hit.t = t;
            const Vec3 axisPoint = a + ba * (y / baba);
            hit.normal = (d * t - axisPoint) * (1.0 / r);
            hit.aux_mm = r;
            return true;
        }
    }
    // End caps: the sphere at whichever end the ray meets the axis beyond.
    const double y = baoa + ((qa > 1e-12) ? (-qb - std::sqrt(h)) / qa : 0.0) * bard;
    const Vec3 cap = (y <= 0.0) ? a : b;
    return hitSphere(d, cap, r, hit);
}

bool hitLeaf(Vec3 d, const Leaf& leaf, HitResult& hit) {
    const Vec3 n = cross(leaf.axisLength, leaf.axisWidth);
    const double denom = dot(d, n);
    if (std::fabs(denom) < 1e-9) return false;
    const double t = dot(leaf.centre_mm, n) / denom;
    if (t <= kNear_mm) return false;
    const Vec3 local = d * t - leaf.centre_mm;
    const double l = dot(local, leaf.axisLength) / leaf.halfLength_mm;
    const double w = dot(local, leaf.axisWidth) / leaf.halfWidth_mm;
    // Lens outline with pointed ends: |w| <= 1 - l^2.
    if (l * l >= 1.0 || std::fabs(w) > 1.0 - l * l) return false;
    hit.t = t;
    hit.normal = denom > 0.0 ? -n : n;
    hit.aux_mm = std::fabs(w) * leaf.halfWidth_mm;
    return true;
}

template <typename Intersect>
void scanBox(const CameraModel& camera, const PixelBox& box, int object, int material,
             SurfaceBuffer& out, Intersect intersect) {
    for (int v = box.v0; v <= box.v1; ++v) {
        for (int u = box.u0; u <= box.u1; ++u) {
            const Vec3 d = pixelRay(camera, u, v);
            HitResult hit;
            if (!intersect(d, hit)) continue;
            const double z = hit.t * d.z;
            const std::size_t i = out.index(u, v);
            if (z >= out.z_mm[i]) continue;
            out.z_mm[i] = z;
            out.object[i] = static_cast<std::uint16_t>(object);
            out.material[i] = material;
            out.normal[i] = hit.normal;
            out.aux_mm[i] = hit.aux_mm;
        }
    }
}

Vec3 minOf(Vec3 a, Vec3 b) { return {std::min(a.x, b.x), std::min(a.y, b.y), std::min(a.z, b.z)}; }
Vec3 maxOf(Vec3 a, Vec3 b) { return {std::max(a.x, b.x), std::max(a.y, b.y), std::max(a.z, b.z)}; }

}  // namespace

void castRays(const Scene& scene, const Pose& cameraFromScene, const CameraModel& camera,
              SurfaceBuffer& out) {
    out.reset(camera.intrinsics.width, camera.intrinsics.height);
    for (const Sphere& s : scene.spheres) {
        const Vec3 c = cameraFromScene.apply(s.centre_mm);
        const Vec3 r{s.radius_mm, s.radius_mm, s.radius_mm};
        scanBox(camera, screenBox(camera, c - r, c + r), s.object, s.material, out,
                [&](Vec3 d, HitResult& h) { return hitSphere(d, c, s.radius_mm, h); });
    }
    for (const Capsule& k : scene.capsules) {
        const Vec3 a = cameraFromScene.apply(k.a_mm);
        const Vec3 b = cameraFromScene.apply(k.b_mm);
        const Vec3 r{k.radius_mm, k.radius_mm, k.radius_mm};
        scanBox(camera, screenBox(camera, minOf(a, b) - r, maxOf(a, b) + r), k.object, k.material, out,
                [&](Vec3 d, HitResult& h) { return hitCapsule(d, a, b, k.radius_mm, h); });
    }
    for (const Leaf& leafInScene : scene.leaves) {
        Leaf leaf = leafInScene;
        leaf.centre_mm = cameraFromScene.apply(leafInScene.centre_mm);
        leaf.axisLength = cameraFromScene.rotate(leafInScene.axisLength);
        leaf.axisWidth = cameraFromScene.rotate(leafInScene.axisWidth);
        const Vec3 e{std::fabs(leaf.axisLength.x) * leaf.halfLength_mm + std::fabs(leaf.axisWidth.x) * leaf.halfWidth_mm,
                     std::fabs(leaf.axisLength.y) * leaf.halfLength_mm + std::fabs(leaf.axisWidth.y) * leaf.halfWidth_mm,
                     std::fabs(leaf.axisLength.z) * leaf.halfLength_mm + std::fabs(leaf.axisWidth.z) * leaf.halfWidth_mm};
        scanBox(camera, screenBox(camera, leaf.centre_mm - e, leaf.centre_mm + e), 0, leaf.material, out,
                [&](Vec3 d, HitResult& h) { return hitLeaf(d, leaf, h); });
    }
}

}  // namespace pickline::scenegen
