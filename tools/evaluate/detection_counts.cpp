#include "tools/evaluate/detection_counts.hpp"

#include <cmath>
#include <limits>

namespace pickline {
namespace {
constexpr double kUndefined = std::numeric_limits<double>::quiet_NaN();
}

double DetectionCounts::precision() const {
    const std::size_t scored = predictions - ignored;
    if (scored == 0) return kUndefined;
    return static_cast<double>(truePositives) / static_cast<double>(scored);
}

double DetectionCounts::recall() const {
    if (expected == 0) return kUndefined;
    return static_cast<double>(truePositives) / static_cast<double>(expected);
}

double DetectionCounts::f1() const {
    const double p = precision();
    const double r = recall();
    if (std::isnan(p) || std::isnan(r)) return kUndefined;
    if (p + r == 0.0) return 0.0;
    return 2.0 * p * r / (p + r);
}

DetectionCounts& DetectionCounts::operator+=(const DetectionCounts& other) {
    expected += other.expected;
    predictions += other.predictions;
    ignored += other.ignored;
    truePositives += other.truePositives;
    falsePositives += other.falsePositives;
    falseNegatives += other.falseNegatives;
    duplicates += other.duplicates;
    return *this;
}

}  // namespace pickline
