#include "algorithms/registration/depth_registration.hpp"

#include <bit>
#include <cmath>
#include <cstddef>
#include <cstring>

#include "algorithms/core/labels.hpp"

namespace pickline::registration {

namespace {

Expected<std::span<float>> carvePlane(Arena& arena, std::size_t count, const char* name) noexcept {
    return arena.allocate<float>(count, name);
}

}  // namespace

Status DepthRegistration::configure(const RegistrationParams& params, const CameraModel& depth,
                                    const CameraModel& colour,
                                    const RigidTransform& colourFromDepth, Arena& arena) noexcept {
    PICKLINE_TRY(depth.validate("registration: depth camera"));
    PICKLINE_TRY(colour.validate("registration: colour camera"));
    PICKLINE_TRY(colourFromDepth.validate("registration: colourFromDepth"));
    if (!(std::isfinite(params.minDepth_mm) && std::isfinite(params.maxDepth_mm) &&
          params.minDepth_mm > 0.0 && params.minDepth_mm <= params.maxDepth_mm)) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange,
                             "registration: working range [%g, %g] mm must be positive and ordered",
                             params.minDepth_mm, params.maxDepth_mm);
    }
    params_ = params;
    width_ = depth.intrinsics.width;
    height_ = depth.intrinsics.height;
    colourWidth_ = colour.intrinsics.width;
    colourHeight_ = colour.intrinsics.height;
    depthUnit_mm_ = static_cast<float>(depth.depthUnit_mm);
    minDepth_mm_ = static_cast<float>(params.minDepth_mm);
    maxDepth_mm_ = static_cast<float>(params.maxDepth_mm);
    gatherLabels_ = params.gatherLabels;
    kernel_ = params.kernel;
    projection_.configure(colour.intrinsics);
    tx_ = static_cast<float>(colourFromDepth.translation_mm.x());
    ty_ = static_cast<float>(colourFromDepth.translation_mm.y());
    tz_ = static_cast<float>(colourFromDepth.translation_mm.z());

    const std::size_t n = static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
    auto rayX = carvePlane(arena, n, "registration.rayX");
    if (!rayX) return std::unexpected(rayX.error());
    auto rayY = carvePlane(arena, n, "registration.rayY");
    if (!rayY) return std::unexpected(rayY.error());
    auto rotX = carvePlane(arena, n, "registration.rotX");
    if (!rotX) return std::unexpected(rotX.error());
    auto rotY = carvePlane(arena, n, "registration.rotY");
    if (!rotY) return std::unexpected(rotY.error());
    auto rotZ = carvePlane(arena, n, "registration.rotZ");
    if (!rotZ) return std::unexpected(rotZ.error());
    auto x = carvePlane(arena, n, "registration.x_mm");
    if (!x) return std::unexpected(x.error());
    auto y = carvePlane(arena, n, "registration.y_mm");
    if (!y) return std::unexpected(y.error());
    auto z = carvePlane(arena, n, "registration.z_mm");
    if (!z) return std::unexpected(z.error());
    auto labels = arena.allocate<std::uint8_t>(n, "registration.labels");
    if (!labels) return std::unexpected(labels.error());
    auto colourPixel = arena.allocate<std::uint32_t>(n, "registration.colour_pixel");
    if (!colourPixel) return std::unexpected(colourPixel.error());
    auto colourZ = carvePlane(arena, n, "registration.colour_z_mm");
    if (!colourZ) return std::unexpected(colourZ.error());
    colourPixel_ = *colourPixel;
    colourZ_ = *colourZ;
    rayX_ = *rayX;
    rayY_ = *rayY;
    rotX_ = *rotX;
    rotY_ = *rotY;
    rotZ_ = *rotZ;
    x_ = ImageView<float>::packed(x->data(), width_, height_);
    y_ = ImageView<float>::packed(y->data(), width_, height_);
    z_ = ImageView<float>::packed(z->data(), width_, height_);
    labels_ = LabelView::packed(labels->data(), width_, height_);
    if (arena.isSizing()) {
        return {};  // a sizing pass has no memory to fill
    }
    // Rays in double through the core model (its undistortion is a fixed iteration count, so
    // the same everywhere), stored as float.
    const Eigen::Matrix3d& r = colourFromDepth.rotation;
    for (int v = 0; v < height_; ++v) {
        for (int u = 0; u < width_; ++u) {
            const std::size_t i = static_cast<std::size_t>(v) * static_cast<std::size_t>(width_) +
                                  static_cast<std::size_t>(u);
            const Eigen::Vector3d ray = depth.backproject(u, v, 1.0);
            const Eigen::Vector3d rotated = r * ray;
            rayX_[i] = static_cast<float>(ray.x());
            rayY_[i] = static_cast<float>(ray.y());
            rotX_[i] = static_cast<float>(rotated.x());
            rotY_[i] = static_cast<float>(rotated.y());
            rotZ_[i] = static_cast<float>(rotated.z());
        }
    }
    return {};
}

void DepthRegistration::registerPixels(const std::uint16_t* depthRow, int v, int u0,
                                       ConstLabelView colourLabels, RegistrationStats& stats) noexcept {
    const std::size_t base = static_cast<std::size_t>(v) * static_cast<std::size_t>(width_);
    const auto [xRow, yRow, zRow, labelRow, colourPixel, colourZ] = rowOutputs(v);
    for (int u = u0; u < width_; ++u) {
        const std::size_t i = base + static_cast<std::size_t>(u);
        const std::uint16_t count = depthRow[u];
        const float z = static_cast<float>(count) * depthUnit_mm_;
        xRow[u] = 0.0f;
        yRow[u] = 0.0f;
        zRow[u] = kNoDepth_mm;
        labelRow[u] = kLabelBackground;
        colourPixel[u] = kNoColourPixel;
        if (count == 0) {
            ++stats.noDepth;
            continue;
        }
        if (!(z >= minDepth_mm_ && z <= maxDepth_mm_)) {
            ++stats.outOfRange;
            continue;
        }
        ++stats.valid;
        xRow[u] = z * rayX_[i];
        yRow[u] = z * rayY_[i];
        zRow[u] = z;
        // Colour frame: R * (z * ray) + t = z * (R * ray) + t.
        const float pcx = z * rotX_[i] + tx_;
        const float pcy = z * rotY_[i] + ty_;
        const float pcz = z * rotZ_[i] + tz_;
        float uc = 0.0f, vc = 0.0f;
        if (!projection_.nearestPixel(pcx, pcy, pcz, uc, vc)) {
            ++stats.outsideColour;
            continue;
        }
        if (gatherLabels_) labelRow[u] = colourLabels.at(static_cast<int>(uc), static_cast<int>(vc));
        colourPixel[u] = static_cast<std::uint32_t>(vc) * static_cast<std::uint32_t>(colourWidth_) +
                         static_cast<std::uint32_t>(uc);
        colourZ[u] = pcz;
    }
}

namespace {

using Float4 = float __attribute__((vector_size(16)));
using Int4 = std::int32_t __attribute__((vector_size(16)));
using Count4 = std::uint16_t __attribute__((vector_size(8)));

inline Float4 loadFloat4(const float* p) noexcept {
    Float4 v;
    std::memcpy(&v, p, sizeof v);
    return v;
}
inline void storeFloat4(float* p, Float4 v) noexcept { std::memcpy(p, &v, sizeof v); }
inline Float4 splat(float v) noexcept { return Float4{v, v, v, v}; }
inline Int4 splat(std::int32_t v) noexcept { return Int4{v, v, v, v}; }
// mask ? a : b, lane by lane (mask lanes all ones or zero).
inline Float4 select(Int4 mask, Float4 a, Float4 b) noexcept {
    return std::bit_cast<Float4>((mask & std::bit_cast<Int4>(a)) | (~mask & std::bit_cast<Int4>(b)));
}
inline Int4 select(Int4 mask, Int4 a, Int4 b) noexcept { return (mask & a) | (~mask & b); }

}  // namespace

// Four pixels a step, each lane the expression of registerPixels() and ColourProjection in the
// same order. "floor(t) >= 0 and floor(t) < W" is "t >= 0 and t < W" for an integer W (false
// for NaN in both), and inside that range floor is the truncating conversion, so the lanes test
// the projected coordinate first and convert only the lanes inside the image.
void DepthRegistration::registerRowLanes(const std::uint16_t* depthRow, int v,
                                         ConstLabelView colourLabels, RegistrationStats& stats) noexcept {
    const std::size_t base = static_cast<std::size_t>(v) * static_cast<std::size_t>(width_);
    const auto [xRow, yRow, zRow, labelRow, colourPixel, colourZ] = rowOutputs(v);
    const float* rayX = rayX_.data() + base;
    const float* rayY = rayY_.data() + base;
    const float* rotX = rotX_.data() + base;
    const float* rotY = rotY_.data() + base;
    const float* rotZ = rotZ_.data() + base;
    const Float4 zero = splat(0.0f), one = splat(1.0f), two = splat(2.0f), half = splat(0.5f);
    const Float4 unit = splat(depthUnit_mm_), lo = splat(minDepth_mm_), hi = splat(maxDepth_mm_);
    const Float4 tx = splat(tx_), ty = splat(ty_), tz = splat(tz_);
    const ColourProjection::Coefficients& c = projection_.coefficients();
    const Float4 fx = splat(c.fx), fy = splat(c.fy), cx = splat(c.cx), cy = splat(c.cy);
    const Float4 k1 = splat(c.k1), k2 = splat(c.k2), k3 = splat(c.k3), p1 = splat(c.p1), p2 = splat(c.p2);
    const Float4 colourW = splat(static_cast<float>(colourWidth_));
    const Float4 colourH = splat(static_cast<float>(colourHeight_));
    const Int4 cw = splat(static_cast<std::int32_t>(colourWidth_));
    Int4 noDepth = splat(0), outOfRange = splat(0), valid = splat(0), outside = splat(0);
    int u = 0;
    for (; u + 4 <= width_; u += 4) {
        Count4 counts;
        std::memcpy(&counts, depthRow + u, sizeof counts);
        const Int4 count = __builtin_convertvector(counts, Int4);
        const Float4 z = __builtin_convertvector(count, Float4) * unit;
        const Int4 none = count == splat(0);
        const Int4 inRange = ~none & (z >= lo) & (z <= hi);
        noDepth -= none;  // all ones is -1
        outOfRange -= ~none & ~inRange;
        valid -= inRange;
        storeFloat4(xRow + u, select(inRange, z * loadFloat4(rayX + u), zero));
        storeFloat4(yRow + u, select(inRange, z * loadFloat4(rayY + u), zero));
        storeFloat4(zRow + u, select(inRange, z, splat(kNoDepth_mm)));
        const Float4 pcx = z * loadFloat4(rotX + u) + tx;
        const Float4 pcy = z * loadFloat4(rotY + u) + ty;
        const Float4 pcz = z * loadFloat4(rotZ + u) + tz;
        Float4 nx = pcx / pcz;
        Float4 ny = pcy / pcz;
        if (c.distorted) {
            const Float4 r2 = nx * nx + ny * ny;
            const Float4 radial = one + r2 * (k1 + r2 * (k2 + r2 * k3));
            const Float4 xd = nx * radial + two * p1 * nx * ny + p2 * (r2 + two * nx * nx);
            const Float4 yd = ny * radial + p1 * (r2 + two * ny * ny) + two * p2 * nx * ny;
            nx = xd;
            ny = yd;
        }
        const Float4 uf = fx * nx + cx + half;
        const Float4 vf = fy * ny + cy + half;
        const Int4 inside = inRange & (pcz > zero) & (uf >= zero) & (vf >= zero) & (uf < colourW) & (vf < colourH);
        outside -= inRange & ~inside;
        const Int4 ui = __builtin_convertvector(select(inside, uf, zero), Int4);
        const Int4 vi = __builtin_convertvector(select(inside, vf, zero), Int4);
        const Int4 pixel = select(inside, vi * cw + ui, splat(static_cast<std::int32_t>(kNoColourPixel)));
        std::memcpy(colourPixel + u, &pixel, sizeof pixel);
        storeFloat4(colourZ + u, select(inside, pcz, loadFloat4(colourZ + u)));
        if (gatherLabels_) {
            for (int l = 0; l < 4; ++l) {
                labelRow[u + l] = inside[l] != 0 ? colourLabels.at(ui[l], vi[l]) : std::uint8_t{kLabelBackground};
            }
        } else {
            std::memset(labelRow + u, kLabelBackground, 4);
        }
    }
    stats.noDepth += static_cast<std::uint32_t>(noDepth[0] + noDepth[1] + noDepth[2] + noDepth[3]);
    stats.outOfRange += static_cast<std::uint32_t>(outOfRange[0] + outOfRange[1] + outOfRange[2] + outOfRange[3]);
    stats.valid += static_cast<std::uint32_t>(valid[0] + valid[1] + valid[2] + valid[3]);
    stats.outsideColour += static_cast<std::uint32_t>(outside[0] + outside[1] + outside[2] + outside[3]);
    if (u < width_) registerPixels(depthRow, v, u, colourLabels, stats);
}

Expected<RegistrationStats> DepthRegistration::process(ConstDepthView depth,
                                                       ConstLabelView colourLabels) noexcept {
    if (labels_.empty()) {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument,
                             "registration: process() before a successful configure()");
    }
    PICKLINE_TRY(checkSize(depth, width_, height_, "registration: depth frame"));
    if (gatherLabels_) PICKLINE_TRY(checkSize(colourLabels, colourWidth_, colourHeight_, "registration: label map"));
    RegistrationStats stats;
    for (int v = 0; v < height_; ++v) {
        if (kernel_ == Kernel::kVector) {
            registerRowLanes(depth.row(v), v, colourLabels, stats);
        } else {
            registerRow(depth.row(v), v, colourLabels, stats);
        }
    }
    return stats;
}

}  // namespace pickline::registration
