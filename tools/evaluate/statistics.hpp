// Summary statistics of a sample, as the papers report them: median and standard deviation
// (litchi Sec. III-B-2), median error MEDE and median absolute deviation MEDAD / MAD
// (citrus eq. 8-9, guava eq. 7), and the tails the timing report needs. Tool code.
#pragma once

#include <cstddef>
#include <vector>

namespace pickline {

struct Summary {
    std::size_t count = 0;
    // All NaN when count == 0 (printed as "-" and written as JSON null).
    double mean = 0.0;
    double std = 0.0;     // population standard deviation (divides by count)
    double median = 0.0;  // MEDE when the sample holds errors (eq. 8)
    double medad = 0.0;   // median(|e_i - median|) (citrus eq. 9, guava eq. 7 "MAD")
    double min = 0.0;
    double max = 0.0;
    double p99 = 0.0;     // nearest rank: the ceil(0.99 n)-th smallest value
};

// Median of an even-sized sample is the mean of the two middle values.
double median(std::vector<double> values);
// Nearest-rank percentile, q in (0, 1]; NaN for an empty sample.
double percentileNearestRank(std::vector<double> values, double q);
Summary summarize(const std::vector<double>& values);

}  // namespace pickline
