#include "algorithms/pipelines/litchi_branch/line_acceptance.hpp"

#include <cmath>

#include "algorithms/core/labels.hpp"

namespace pickline::pipelines {

namespace {

bool finiteNonNegative(float v) noexcept { return std::isfinite(v) && v >= 0.0f; }

}  // namespace

Status LineAcceptance::configure(const LineAcceptanceParams& params, const Intrinsics& cellCamera,
                                 const RigidTransform& cellFromDepth, int scale) noexcept {
    if (!(finiteNonNegative(params.minContribution) && params.minContribution <= 1.0f)) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange, "line acceptance: minContribution %g not in 0..1",
                             static_cast<double>(params.minContribution));
    }
    if (!finiteNonNegative(params.minLength_mm) || !finiteNonNegative(params.maxLength_mm) ||
        !finiteNonNegative(params.fruitRadius_mm)) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange,
                             "line acceptance: lengths and the fruit radius must be finite and >= 0");
    }
    if (params.maxLength_mm > 0.0f && params.maxLength_mm < params.minLength_mm) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange,
                             "line acceptance: maxLength_mm %g below minLength_mm %g",
                             static_cast<double>(params.maxLength_mm),
                             static_cast<double>(params.minLength_mm));
    }
    if (params.minFruitSamples < 1 || params.minFruitSamples > 10000) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange, "line acceptance: minFruitSamples %d not in 1..10000",
                             params.minFruitSamples);
    }
    if (params.maxWindowCells < 1 || params.maxWindowCells > 1024) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange, "line acceptance: maxWindowCells %d not in 1..1024",
                             params.maxWindowCells);
    }
    if (scale < 1) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange, "line acceptance: scale %d must be >= 1", scale);
    }
    if (!(cellCamera.fx > 0.0 && cellCamera.fy > 0.0)) {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument, "line acceptance: focal lengths must be > 0");
    }
    params_ = params;
    fx_ = static_cast<float>(cellCamera.fx);
    fy_ = static_cast<float>(cellCamera.fy);
    cx_ = static_cast<float>(cellCamera.cx);
    cy_ = static_cast<float>(cellCamera.cy);
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) r_[r * 3 + c] = static_cast<float>(cellFromDepth.rotation(r, c));
        t_[r] = static_cast<float>(cellFromDepth.translation_mm(r));
    }
    scale_ = scale;
    configured_ = true;
    return {};
}

bool LineAcceptance::fruitNear(const Eigen::Vector3f& p, const FruitSamples& fruit) const noexcept {
    const float x = r_[0] * p.x() + r_[1] * p.y() + r_[2] * p.z() + t_[0];
    const float y = r_[3] * p.x() + r_[4] * p.y() + r_[5] * p.z() + t_[1];
    const float z = r_[6] * p.x() + r_[7] * p.y() + r_[8] * p.z() + t_[2];
    if (!(z > 0.0f)) return false;
    const float radius = params_.fruitRadius_mm;
    // A sample within `radius` in 3D is no nearer the camera than z - radius, so its image offset
    // is at most radius * f / (z - radius) pixels; one cell more for the rounding of both.
    const float nearZ = z - radius > 1.0f ? z - radius : 1.0f;
    const float focal = fx_ > fy_ ? fx_ : fy_;
    const float reachCells = radius * focal / nearZ / static_cast<float>(scale_) + 1.0f;
    const int reach = reachCells < static_cast<float>(params_.maxWindowCells)
                          ? static_cast<int>(reachCells)
                          : params_.maxWindowCells;
    const int cu = static_cast<int>(std::floor((fx_ * x / z + cx_ + 0.5f) / static_cast<float>(scale_)));
    const int cv = static_cast<int>(std::floor((fy_ * y / z + cy_ + 0.5f) / static_cast<float>(scale_)));
    const int w = fruit.labels.width();
    const int h = fruit.labels.height();
    const int x0 = cu - reach < 0 ? 0 : cu - reach;
    const int x1 = cu + reach >= w ? w - 1 : cu + reach;
    const int y0 = cv - reach < 0 ? 0 : cv - reach;
    const int y1 = cv + reach >= h ? h - 1 : cv + reach;
    const float r2 = radius * radius;
    const float* xs = fruit.xyz.x_mm.data();
    const float* ys = fruit.xyz.y_mm.data();
    const float* zs = fruit.xyz.z_mm.data();
    const auto samples = static_cast<std::uint32_t>(fruit.xyz.width()) *
                         static_cast<std::uint32_t>(fruit.xyz.height());
    int found = 0;
    for (int gy = y0; gy <= y1; ++gy) {
        const std::uint8_t* row = fruit.labels.row(gy);
        for (int gx = x0; gx <= x1; ++gx) {
            if (row[gx] != kLabelFruit) continue;
            const auto cell = static_cast<std::uint32_t>(gy * w + gx);
            const std::uint32_t s = fruit.grid != nullptr ? fruit.grid->sampleInCell(cell) : cell;
            if (s >= samples || !registration::hasDepth(zs[s])) continue;
            const float dx = xs[s] - p.x();
            const float dy = ys[s] - p.y();
            const float dz = zs[s] - p.z();
            if (dx * dx + dy * dy + dz * dz <= r2 && ++found >= params_.minFruitSamples) return true;
        }
    }
    return false;
}

Expected<LineAcceptanceStats> LineAcceptance::process(std::span<PickingLine> lines,
                                                      std::uint32_t count,
                                                      const FruitSamples& fruit) const noexcept {
    if (!configured_) {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument, "line acceptance: process() before configure()");
    }
    if (count > lines.size()) {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument, "line acceptance: %u lines in a span of %zu",
                             count, lines.size());
    }
    const bool checkFruit = params_.fruitRadius_mm > 0.0f;
    if (checkFruit && !fruit.grid && (fruit.labels.width() != fruit.xyz.width() ||
                                      fruit.labels.height() != fruit.xyz.height())) {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument,
                             "line acceptance: labels %dx%d without a grid must match the XYZ planes %dx%d",
                             fruit.labels.width(), fruit.labels.height(), fruit.xyz.width(),
                             fruit.xyz.height());
    }
    LineAcceptanceStats stats;
    for (std::uint32_t i = 0; i < count; ++i) {
        const PickingLine& l = lines[i];
        const float length = (l.p1_mm - l.p0_mm).norm();
        if (l.confidence < params_.minContribution) {
            ++stats.lowContribution;
        } else if (length < params_.minLength_mm) {
            ++stats.tooShort;
        } else if (params_.maxLength_mm > 0.0f && length > params_.maxLength_mm) {
            ++stats.tooLong;
        } else if (checkFruit && !fruitNear(l.p0_mm, fruit)) {
            ++stats.noFruitAtLowerEnd;
        } else {
            if (stats.accepted != i) lines[stats.accepted] = l;
            ++stats.accepted;
        }
    }
    return stats;
}

}  // namespace pickline::pipelines
