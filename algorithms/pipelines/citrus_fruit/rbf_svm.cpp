#include "algorithms/pipelines/citrus_fruit/rbf_svm.hpp"

#include "algorithms/core/text_lines.hpp"

#include <cmath>

namespace pickline::pipelines {

namespace {

// "key v" with one number.
bool keyValue(TextLines& in, std::string_view key, double& v) {
    std::string_view line;
    return in.next(line) && nextWord(line) == key && parseNumber(nextWord(line), v) && nextWord(line).empty();
}

// "key v1 .. vn" with exactly n numbers.
bool keyValues(TextLines& in, std::string_view key, std::size_t n, double* out) {
    std::string_view line;
    if (!in.next(line) || nextWord(line) != key) return false;
    for (std::size_t i = 0; i < n; ++i) {
        if (!parseNumber(nextWord(line), out[i])) return false;
    }
    return nextWord(line).empty();
}

}  // namespace

Expected<RbfSvm> RbfSvm::parse(std::string_view text, std::size_t expectedFeatures, const char* src) {
    TextLines in{text};
    std::string_view line;
    if (!in.next(line) || nextWord(line) != "pickline-svm" || nextWord(line) != "1" || !nextWord(line).empty()) {
        return PICKLINE_FAIL(ErrorCode::kFormat, "%s: not a pickline SVM file (first line 'pickline-svm 1')", src);
    }
    RbfSvm svm;
    double features = 0.0;
    if (!keyValue(in, "features", features) || features != static_cast<double>(expectedFeatures) ||
        expectedFeatures == 0 || expectedFeatures > kMaxFeatures) {
        return PICKLINE_FAIL(ErrorCode::kFormat, "%s:%d: expected 'features %zu'", src, in.number, expectedFeatures);
    }
    svm.features_ = expectedFeatures;
    if (!keyValue(in, "gamma", svm.gamma_) || !(svm.gamma_ > 0.0)) {
        return PICKLINE_FAIL(ErrorCode::kParse, "%s:%d: expected 'gamma G' with G > 0", src, in.number);
    }
    if (!keyValue(in, "intercept", svm.intercept_)) {
        return PICKLINE_FAIL(ErrorCode::kParse, "%s:%d: expected 'intercept B'", src, in.number);
    }
    const std::size_t n = svm.features_;
    svm.mean_.resize(n);
    std::vector<double> scale(n);
    if (!keyValues(in, "mean", n, svm.mean_.data())) {
        return PICKLINE_FAIL(ErrorCode::kParse, "%s:%d: expected 'mean' and %zu values", src, in.number, n);
    }
    if (!keyValues(in, "scale", n, scale.data())) {
        return PICKLINE_FAIL(ErrorCode::kParse, "%s:%d: expected 'scale' and %zu values", src, in.number, n);
    }
    svm.invScale_.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
        if (!(scale[k] > 0.0)) {
            return PICKLINE_FAIL(ErrorCode::kOutOfRange, "%s:%d: scale of feature %zu is %g, not positive", src,
                                 in.number, k, scale[k]);
        }
        svm.invScale_[k] = 1.0 / scale[k];
    }
    double count = 0.0;
    if (!keyValue(in, "support_vectors", count) || count < 1.0 || count > static_cast<double>(kMaxSupportVectors) ||
        count != std::floor(count)) {
        return PICKLINE_FAIL(ErrorCode::kParse, "%s:%d: expected 'support_vectors N' with N 1..%zu", src, in.number,
                             kMaxSupportVectors);
    }
    const auto m = static_cast<std::size_t>(count);
    svm.coef_.resize(m);
    svm.sv_.resize(m * n);
    std::vector<double> row(n + 1);
    for (std::size_t i = 0; i < m; ++i) {
        if (!keyValues(in, "sv", n + 1, row.data())) {
            return PICKLINE_FAIL(ErrorCode::kParse, "%s:%d: support vector %zu of %zu: expected 'sv' and %zu values",
                                 src, in.number, i + 1, m, n + 1);
        }
        svm.coef_[i] = row[0];
        for (std::size_t k = 0; k < n; ++k) svm.sv_[i * n + k] = row[k + 1];
    }
    if (in.next(line)) {
        return PICKLINE_FAIL(ErrorCode::kParse, "%s:%d: unexpected text after the support vectors", src, in.number);
    }
    return svm;
}

double RbfSvm::decision(std::span<const float> x) const noexcept {
    const std::size_t n = features_;
    double z[kMaxFeatures];
    for (std::size_t k = 0; k < n; ++k) z[k] = (static_cast<double>(x[k]) - mean_[k]) * invScale_[k];
    double f = 0.0;
    const double* sv = sv_.data();
    for (std::size_t i = 0; i < coef_.size(); ++i, sv += n) {
        double d2 = 0.0;
        for (std::size_t k = 0; k < n; ++k) {
            const double d = z[k] - sv[k];
            d2 += d * d;
        }
        f += coef_[i] * std::exp(-gamma_ * d2);
    }
    return f + intercept_;
}

}  // namespace pickline::pipelines
