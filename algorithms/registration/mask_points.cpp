#include "algorithms/registration/mask_points.hpp"

namespace pickline::registration {

Expected<MaskPointsStats> maskToPoints(ConstLabelView mask, const XyzPlanes& xyz,
                                       PointCloud& cloud) noexcept {
    PICKLINE_TRY(checkSize(mask, xyz.width(), xyz.height(), "mask points: mask"));
    PICKLINE_TRY(checkSize(xyz.x_mm, xyz.width(), xyz.height(), "mask points: x plane"));
    PICKLINE_TRY(checkSize(xyz.y_mm, xyz.width(), xyz.height(), "mask points: y plane"));
    cloud.clear();
    MaskPointsStats stats;
    const int width = mask.width();
    for (int v = 0; v < mask.height(); ++v) {
        const std::uint8_t* m = mask.row(v);
        const float* x = xyz.x_mm.row(v);
        const float* y = xyz.y_mm.row(v);
        const float* z = xyz.z_mm.row(v);
        for (int u = 0; u < width; ++u) {
            if (m[u] == 0) continue;
            ++stats.maskPixels;
            if (!hasDepth(z[u])) {
                ++stats.noDepth;
                continue;
            }
            const auto pixel = static_cast<std::uint32_t>(v) * static_cast<std::uint32_t>(width) +
                               static_cast<std::uint32_t>(u);
            if (cloud.push(x[u], y[u], z[u], pixel)) {
                ++stats.added;
            } else {
                ++stats.overflow;
            }
        }
    }
    return stats;
}

}  // namespace pickline::registration
