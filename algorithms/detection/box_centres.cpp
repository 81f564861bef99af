#include "algorithms/detection/box_centres.hpp"

#include <algorithm>
#include <cmath>

namespace pickline::detection {

float medianOf(float* values, std::size_t n) noexcept {
    const std::size_t mid = n / 2;
    std::nth_element(values, values + mid, values + n);
    const float upper = values[mid];
    if (n % 2 == 1) return upper;
    const float lower = *std::max_element(values, values + mid);
    return 0.5f * (lower + upper);
}

Status BoxCentres::configure(const BoxCentreParams& params, const CameraModel& colourCamera,
                             Arena& arena) noexcept {
    if (!(params.windowFraction > 0.0f && params.windowFraction <= 1.0f)) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange, "box centres: windowFraction %g must be in (0, 1]",
                             static_cast<double>(params.windowFraction));
    }
    if (params.minSamples < 1 || params.maxWindowCells < params.minSamples) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange,
                             "box centres: minSamples %u must be 1..maxWindowCells (%u)", params.minSamples,
                             params.maxWindowCells);
    }
    PICKLINE_TRY(colourCamera.validate("box centres: colour camera"));
    params_ = params;
    colour_ = colourCamera;
    auto window = arena.allocate<float>(params.maxWindowCells, "box_centres.window");
    if (!window) return std::unexpected(window.error());
    window_ = *window;
    return {};
}

float BoxCentres::windowDepth(const Detection& d, const registration::ColourGridRegistration& grid) noexcept {
    const float s = static_cast<float>(grid.scale());
    const float halfW = 0.5f * params_.windowFraction * d.width_px();
    const float halfH = 0.5f * params_.windowFraction * d.height_px();
    const float cx = d.centreX_px();
    const float cy = d.centreY_px();
    // Cells whose colour pixels [j s, (j + 1) s) meet the window; at least the centre's cell.
    const int gx0 = std::max(0, static_cast<int>(std::floor((cx - halfW) / s)));
    const int gy0 = std::max(0, static_cast<int>(std::floor((cy - halfH) / s)));
    const int gx1 = std::min(grid.width() - 1, std::max(gx0, static_cast<int>(std::ceil((cx + halfW) / s)) - 1));
    const int gy1 = std::min(grid.height() - 1, std::max(gy0, static_cast<int>(std::ceil((cy + halfH) / s)) - 1));
    if (gx1 < gx0 || gy1 < gy0) return 0.0f;
    const std::size_t cells = static_cast<std::size_t>(gx1 - gx0 + 1) * static_cast<std::size_t>(gy1 - gy0 + 1);
    // A window beyond the scratch is read every `step` cells along both axes.
    int step = 1;
    while (cells / (static_cast<std::size_t>(step) * static_cast<std::size_t>(step)) > window_.size()) ++step;
    std::size_t n = 0;
    const auto gw = static_cast<std::uint32_t>(grid.width());
    for (int gy = gy0; gy <= gy1; gy += step) {
        for (int gx = gx0; gx <= gx1 && n < window_.size(); gx += step) {
            const std::uint32_t cell = static_cast<std::uint32_t>(gy) * gw + static_cast<std::uint32_t>(gx);
            if (grid.sampleInCell(cell) == registration::ColourGridRegistration::kNoSample) continue;
            window_[n++] = grid.sampleZInCell(cell);
        }
    }
    if (n < params_.minSamples) return 0.0f;
    return medianOf(window_.data(), n);
}

Expected<BoxCentreStats> BoxCentres::process(std::span<const Detection> detections,
                                             const registration::ColourGridRegistration& grid, PointCloud& centres,
                                             std::span<float> radius_mm) noexcept {
    if (radius_mm.size() < centres.capacity()) {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument, "box centres: %zu radii for %zu points", radius_mm.size(),
                             centres.capacity());
    }
    if (window_.empty()) return PICKLINE_FAIL(ErrorCode::kInternal, "box centres: process before configure");
    centres.clear();
    BoxCentreStats stats;
    const double fx = colour_.intrinsics.fx;
    const double fy = colour_.intrinsics.fy;
    for (std::size_t i = 0; i < detections.size(); ++i) {
        const Detection& d = detections[i];
        const float z = windowDepth(d, grid);
        if (!(z > 0.0f)) {
            ++stats.noDepth;
            continue;
        }
        Eigen::Vector3d p = colour_.backproject(static_cast<double>(d.centreX_px()) - 0.5,
                                                static_cast<double>(d.centreY_px()) - 0.5, static_cast<double>(z));
        const double radius = 0.25 * (static_cast<double>(d.width_px()) / fx + static_cast<double>(d.height_px()) / fy) *
                              static_cast<double>(z);
        if (params_.centre == CentreDepth::kSphereCentre) {
            const double range = p.norm();
            p *= (range + radius) / range;
        }
        const std::size_t k = centres.size();
        if (!centres.push(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()),
                          static_cast<std::uint32_t>(i))) {
            ++stats.overflow;
            continue;
        }
        radius_mm[k] = static_cast<float>(radius);
        ++stats.located;
    }
    return stats;
}

}  // namespace pickline::detection
