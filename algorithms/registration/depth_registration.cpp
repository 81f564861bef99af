#include "algorithms/registration/depth_registration.hpp"

#include <cmath>
#include <cstddef>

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

void DepthRegistration::registerRow(const std::uint16_t* depthRow, int v,
                                    ConstLabelView colourLabels, RegistrationStats& stats) noexcept {
    const std::size_t base = static_cast<std::size_t>(v) * static_cast<std::size_t>(width_);
    float* xRow = x_.row(v);
    float* yRow = y_.row(v);
    float* zRow = z_.row(v);
    std::uint8_t* labelRow = labels_.row(v);
    std::uint32_t* colourPixel = colourPixel_.data() + base;
    float* colourZ = colourZ_.data() + base;
    for (int u = 0; u < width_; ++u) {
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
        registerRow(depth.row(v), v, colourLabels, stats);
    }
    return stats;
}

}  // namespace pickline::registration
