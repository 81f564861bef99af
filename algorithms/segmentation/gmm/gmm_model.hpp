// The two colour models of the citrus paper's Bayes classifier (Sec. 2.2.2): one Gaussian mixture
// for the foreground (fruit) and one for the background on RGB (0..255 per channel), with the
// foreground prior p(y1); p(y2) = 1 - p(y1). Trained by tools/gmm/train_gmm.py (EM, 5 + 5
// full-covariance components as in the paper) and stored as a plain text file (models/gmm/):
//
//   pickline-gmm 1
//   crop citrus
//   prior_foreground 0.0712
//   foreground 5
//   component <weight> <mean r g b> <covariance, 9 values row-major>
//   ... (5 lines)
//   background 5
//   component ...
//
// Lines starting with '#' and blank lines are ignored. Parsing is start-up code: the text comes
// from the caller (the firmware reads the file), the model precomputes each component's inverse
// covariance and log normaliser, and evaluation is double precision with a fixed order.
#pragma once

#include <array>
#include <cstddef>
#include <string_view>

#include "algorithms/core/error.hpp"

namespace pickline::segmentation {

struct GmmComponent {
    double weight = 0.0;
    std::array<double, 3> mean{};
    std::array<double, 9> covariance{};  // row-major, symmetric positive definite
    // Derived at parse time.
    std::array<double, 9> inverse{};
    double logNormaliser = 0.0;          // log(weight) - 0.5 (D log 2 pi + log |Sigma|)
};

struct GaussianMixture {
    static constexpr std::size_t kMaxComponents = 16;
    std::array<GmmComponent, kMaxComponents> components{};
    std::size_t count = 0;

    // log p(C | y) for colour c (r, g, b).
    double logDensity(double r, double g, double b) const noexcept;
};

struct GmmModel {
    std::array<char, 32> crop{};         // "citrus"
    double priorForeground = 0.5;        // p(y1)
    GaussianMixture foreground;
    GaussianMixture background;

    // Eq. 3: p(y1 | C) for colour c.
    double posteriorForeground(double r, double g, double b) const noexcept;
};

// Parses the text format above. `sourceName` prefixes messages ("models/gmm/citrus.gmm:7: ...").
// Fails on a wrong header, a missing or malformed line, weights that are not positive or do not
// sum to 1 (within 1e-3), a covariance that is not symmetric positive definite, or a prior
// outside (0, 1).
Expected<GmmModel> parseGmmModel(std::string_view text, const char* sourceName);

}  // namespace pickline::segmentation
