// A trained RBF-kernel support vector machine (the citrus paper's false-positive filter, Sec.
// 2.2.4.2), evaluated exactly as scikit-learn's SVC.decision_function:
//   z_k = (x_k - mean_k) / scale_k                   (the trainer's standard scaling)
//   f(x) = sum_i coef_i exp(-gamma |z - sv_i|^2) + intercept
// f > threshold (0 by default) is a fruit. The model is a plain text file written by
// tools/citrus/train_svm.py:
//
//   pickline-svm 1
//   features 366
//   gamma 0.0027
//   intercept -0.41
//   mean <366 values>
//   scale <366 values>
//   support_vectors 120
//   sv <coef> <366 values, scaled>      (one line per support vector)
//
// Lines starting with '#' and blank lines are ignored. Parsing is start-up code (it may
// allocate); decision() reads the parsed arrays only and never allocates. Double accumulation in
// a fixed order; exp of the kernel from libm (glibc's double exp is correctly rounded).
#pragma once

#include <cstddef>
#include <span>
#include <string_view>
#include <vector>

#include "algorithms/core/error.hpp"

namespace pickline::pipelines {

class RbfSvm {
public:
    static constexpr std::size_t kMaxFeatures = 4096;
    static constexpr std::size_t kMaxSupportVectors = 100000;

    // Fails on a wrong header, a missing or malformed line, a non-finite value, a scale that is
    // not positive, or a feature count other than `expectedFeatures`. `sourceName` prefixes messages.
    static Expected<RbfSvm> parse(std::string_view text, std::size_t expectedFeatures, const char* sourceName);

    // The decision value of one feature vector (features() values).
    double decision(std::span<const float> x) const noexcept;

    std::size_t features() const noexcept { return features_; }
    std::size_t supportVectors() const noexcept { return coef_.size(); }
    double gamma() const noexcept { return gamma_; }

private:
    std::size_t features_ = 0;
    double gamma_ = 0.0;
    double intercept_ = 0.0;
    std::vector<double> mean_;
    std::vector<double> invScale_;
    std::vector<double> coef_;
    std::vector<double> sv_;  // supportVectors x features, row-major
};

}  // namespace pickline::pipelines
