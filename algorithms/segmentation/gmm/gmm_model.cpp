#include "algorithms/segmentation/gmm/gmm_model.hpp"

#include "algorithms/core/text_lines.hpp"

#include <cmath>
#include <cstring>
#include <string>

namespace pickline::segmentation {

namespace {

constexpr double kLog2Pi = 1.8378770664093454836;

// Inverse and log-determinant of a symmetric 3x3 matrix through its Cholesky factor; false when
// it is not positive definite.
bool invertSpd(const std::array<double, 9>& a, std::array<double, 9>& inv, double& logDet) {
    const double l00sq = a[0];
    if (!(l00sq > 0.0)) return false;
    const double l00 = std::sqrt(l00sq);
    const double l10 = a[3] / l00;
    const double l20 = a[6] / l00;
    const double l11sq = a[4] - l10 * l10;
    if (!(l11sq > 0.0)) return false;
    const double l11 = std::sqrt(l11sq);
    const double l21 = (a[7] - l20 * l10) / l11;
    const double l22sq = a[8] - l20 * l20 - l21 * l21;
    if (!(l22sq > 0.0)) return false;
    const double l22 = std::sqrt(l22sq);
    logDet = 2.0 * (std::log(l00) + std::log(l11) + std::log(l22));
    // L^-1 (lower triangular), then inv = L^-T L^-1.
    const double m00 = 1.0 / l00;
    const double m11 = 1.0 / l11;
    const double m22 = 1.0 / l22;
    const double m10 = -l10 * m00 / l11;
    const double m21 = -l21 * m11 / l22;
    const double m20 = -(l20 * m00 + l21 * m10) / l22;
    inv[0] = m00 * m00 + m10 * m10 + m20 * m20;
    inv[1] = m10 * m11 + m20 * m21;
    inv[2] = m20 * m22;
    inv[4] = m11 * m11 + m21 * m21;
    inv[5] = m21 * m22;
    inv[8] = m22 * m22;
    inv[3] = inv[1];
    inv[6] = inv[2];
    inv[7] = inv[5];
    return true;
}

Expected<std::size_t> readCount(TextLines& in, const char* src, const char* key) {
    std::string_view line;
    if (!in.next(line)) {
        return PICKLINE_FAIL(ErrorCode::kParse, "%s: ends before '%s N'", src, key);
    }
    const std::string_view k = nextWord(line);
    double n = 0.0;
    if (k != key || !parseNumber(nextWord(line), n) || !nextWord(line).empty() || n < 1.0 ||
        n > static_cast<double>(GaussianMixture::kMaxComponents) || n != std::floor(n)) {
        return PICKLINE_FAIL(ErrorCode::kParse, "%s:%d: expected '%s N' with N 1..%zu", src,
                             in.number, key, GaussianMixture::kMaxComponents);
    }
    return static_cast<std::size_t>(n);
}

Status readMixture(TextLines& in, const char* src, const char* key, GaussianMixture& mix) {
    auto count = readCount(in, src, key);
    if (!count) return std::unexpected(count.error());
    mix.count = *count;
    double weightSum = 0.0;
    for (std::size_t j = 0; j < mix.count; ++j) {
        std::string_view line;
        if (!in.next(line)) {
            return PICKLINE_FAIL(ErrorCode::kParse, "%s: %s has %zu of %zu component lines", src, key, j,
                                 mix.count);
        }
        GmmComponent& c = mix.components[j];
        double v[13];
        bool ok = nextWord(line) == "component";
        for (double& x : v) ok = ok && parseNumber(nextWord(line), x);
        ok = ok && nextWord(line).empty();
        if (!ok) {
            return PICKLINE_FAIL(ErrorCode::kParse,
                                 "%s:%d: expected 'component weight r g b' and 9 covariance values",
                                 src, in.number);
        }
        c.weight = v[0];
        for (int i = 0; i < 3; ++i) c.mean[static_cast<std::size_t>(i)] = v[1 + i];
        for (int i = 0; i < 9; ++i) c.covariance[static_cast<std::size_t>(i)] = v[4 + i];
        if (!(c.weight > 0.0)) {
            return PICKLINE_FAIL(ErrorCode::kOutOfRange, "%s:%d: component weight %g must be positive",
                                 src, in.number, c.weight);
        }
        const auto& s = c.covariance;
        const double tol = 1e-9 * (std::fabs(s[0]) + std::fabs(s[4]) + std::fabs(s[8]));
        if (std::fabs(s[1] - s[3]) > tol || std::fabs(s[2] - s[6]) > tol || std::fabs(s[5] - s[7]) > tol) {
            return PICKLINE_FAIL(ErrorCode::kFormat, "%s:%d: covariance is not symmetric", src, in.number);
        }
        double logDet = 0.0;
        if (!invertSpd(c.covariance, c.inverse, logDet)) {
            return PICKLINE_FAIL(ErrorCode::kFormat, "%s:%d: covariance is not positive definite", src,
                                 in.number);
        }
        c.logNormaliser = std::log(c.weight) - 0.5 * (3.0 * kLog2Pi + logDet);
        weightSum += c.weight;
    }
    if (std::fabs(weightSum - 1.0) > 1e-3) {
        return PICKLINE_FAIL(ErrorCode::kFormat, "%s: %s weights sum to %.6f, not 1", src, key, weightSum);
    }
    return {};
}

}  // namespace

double GaussianMixture::logDensity(double r, double g, double b) const noexcept {
    // log-sum-exp over the components, largest term first, so that far colours do not underflow.
    double terms[kMaxComponents];
    double largest = -INFINITY;
    for (std::size_t j = 0; j < count; ++j) {
        const GmmComponent& c = components[j];
        const double d0 = r - c.mean[0];
        const double d1 = g - c.mean[1];
        const double d2 = b - c.mean[2];
        const auto& m = c.inverse;
        const double q = d0 * (m[0] * d0 + m[1] * d1 + m[2] * d2) + d1 * (m[3] * d0 + m[4] * d1 + m[5] * d2) +
                         d2 * (m[6] * d0 + m[7] * d1 + m[8] * d2);
        terms[j] = c.logNormaliser - 0.5 * q;
        if (terms[j] > largest) largest = terms[j];
    }
    double sum = 0.0;
    for (std::size_t j = 0; j < count; ++j) sum += std::exp(terms[j] - largest);
    return largest + std::log(sum);
}

double GmmModel::posteriorForeground(double r, double g, double b) const noexcept {
    const double lf = foreground.logDensity(r, g, b) + std::log(priorForeground);
    const double lb = background.logDensity(r, g, b) + std::log(1.0 - priorForeground);
    // p = e^lf / (e^lf + e^lb) = 1 / (1 + e^(lb - lf))
    return 1.0 / (1.0 + std::exp(lb - lf));
}

Expected<GmmModel> parseGmmModel(std::string_view text, const char* src) {
    TextLines in{text};
    GmmModel model;
    std::string_view line;
    if (!in.next(line) || nextWord(line) != "pickline-gmm" || nextWord(line) != "1" || !nextWord(line).empty()) {
        return PICKLINE_FAIL(ErrorCode::kFormat, "%s: not a pickline GMM file (first line 'pickline-gmm 1')",
                             src);
    }
    if (!in.next(line) || nextWord(line) != "crop") {
        return PICKLINE_FAIL(ErrorCode::kParse, "%s:%d: expected 'crop NAME'", src, in.number);
    }
    const std::string_view crop = nextWord(line);
    if (crop.empty() || crop.size() >= model.crop.size() || !nextWord(line).empty()) {
        return PICKLINE_FAIL(ErrorCode::kParse, "%s:%d: expected 'crop NAME' (1..31 characters)", src,
                             in.number);
    }
    std::memcpy(model.crop.data(), crop.data(), crop.size());
    if (!in.next(line) || nextWord(line) != "prior_foreground" || !parseNumber(nextWord(line), model.priorForeground) ||
        !nextWord(line).empty()) {
        return PICKLINE_FAIL(ErrorCode::kParse, "%s:%d: expected 'prior_foreground P'", src, in.number);
    }
    if (!(model.priorForeground > 0.0 && model.priorForeground < 1.0)) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange, "%s:%d: prior_foreground %g must be in (0, 1)", src,
                             in.number, model.priorForeground);
    }
    PICKLINE_TRY(readMixture(in, src, "foreground", model.foreground));
    PICKLINE_TRY(readMixture(in, src, "background", model.background));
    if (in.next(line)) {
        return PICKLINE_FAIL(ErrorCode::kParse, "%s:%d: unexpected text after the background mixture", src,
                             in.number);
    }
    return model;
}

}  // namespace pickline::segmentation
