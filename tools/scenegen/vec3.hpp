// A plain 3-vector of doubles for the scene generator. Written out component by component (no
// SIMD reductions) so that every sum is evaluated in the same order on x86_64 and aarch64.
#pragma once

#include <cmath>

namespace pickline::scenegen {

struct Vec3 {
    double x = 0.0;
    double y = 0.0;
    double z = 0.0;

    friend Vec3 operator+(Vec3 a, Vec3 b) noexcept { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
    friend Vec3 operator-(Vec3 a, Vec3 b) noexcept { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
    friend Vec3 operator-(Vec3 a) noexcept { return {-a.x, -a.y, -a.z}; }
    friend Vec3 operator*(Vec3 a, double s) noexcept { return {a.x * s, a.y * s, a.z * s}; }
    friend Vec3 operator*(double s, Vec3 a) noexcept { return {a.x * s, a.y * s, a.z * s}; }
};

inline double dot(Vec3 a, Vec3 b) noexcept { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vec3 cross(Vec3 a, Vec3 b) noexcept {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double norm(Vec3 a) noexcept { return std::sqrt(dot(a, a)); }
// Unit vector along `a`; `a` itself when it is (nearly) zero.
inline Vec3 normalised(Vec3 a) noexcept {
    const double n = norm(a);
    return n > 1e-12 ? a * (1.0 / n) : a;
}
inline Vec3 lerp(Vec3 a, Vec3 b, double t) noexcept { return a + (b - a) * t; }

// Row-major 3x3 matrix with the rigid-transform helpers the renderer needs.
struct Mat3 {
    double m[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};

    Vec3 operator*(Vec3 v) const noexcept {
        return {m[0] * v.x + m[1] * v.y + m[2] * v.z, m[3] * v.x + m[4] * v.y + m[5] * v.z,
                m[6] * v.x + m[7] * v.y + m[8] * v.z};
    }
    Mat3 operator*(const Mat3& b) const noexcept {
        Mat3 r;
        for (int i = 0; i < 3; ++i) {
            for (int j = 0; j < 3; ++j) {
                r.m[i * 3 + j] = m[i * 3 + 0] * b.m[0 * 3 + j] + m[i * 3 + 1] * b.m[1 * 3 + j] +
                                 m[i * 3 + 2] * b.m[2 * 3 + j];
            }
        }
        return r;
    }
    Mat3 transposed() const noexcept {
        Mat3 r;
        for (int i = 0; i < 3; ++i) {
            for (int j = 0; j < 3; ++j) r.m[i * 3 + j] = m[j * 3 + i];
        }
        return r;
    }
};

// p_to = rotation * p_from + translation_mm.
struct Pose {
    Mat3 rotation;
    Vec3 translation_mm;

    Vec3 apply(Vec3 p) const noexcept { return rotation * p + translation_mm; }
    Vec3 rotate(Vec3 v) const noexcept { return rotation * v; }
    Pose inverse() const noexcept {
        Pose inv;
        inv.rotation = rotation.transposed();
        inv.translation_mm = -(inv.rotation * translation_mm);
        return inv;
    }
};

}  // namespace pickline::scenegen
