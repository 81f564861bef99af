// One-to-one assignment of predictions to truth objects with a gate. Among all assignments that
// use only allowed pairs it takes one with the most pairs, and among those one with the least
// total cost (Hungarian method, Kuhn-Munkres with potentials, O(n^3) on n = max(rows, cols)).
// The scan order is fixed, so equal inputs in equal order give equal assignments; among several
// optimal assignments the one found first in that order is kept. Tool code: may allocate.
#pragma once

#include <cstddef>
#include <vector>

namespace pickline {

// `cost` is row-major rows x cols: rows are predictions, cols are truth objects. A pair is
// allowed when its cost is finite; +infinity (or NaN) forbids it. Returns, for each row, the
// matched column or -1.
std::vector<int> assignGated(const std::vector<double>& cost, int rows, int cols);

}  // namespace pickline

namespace pickline {

struct MatchedPair {
    int prediction = -1;
    int truth = -1;
    double cost = 0.0;
};

// One matching round over the predictions not yet `taken` and `truthCount` truth objects;
// `cost(prediction, truth)` returns the pair's cost, or +infinity when the gate rejects it.
// Marks the matched predictions taken; pairs come out in prediction order.
template <typename CostFn>
std::vector<MatchedPair> matchRemaining(std::vector<bool>& taken, int truthCount, CostFn cost) {
    std::vector<int> free;
    for (std::size_t i = 0; i < taken.size(); ++i) {
        if (!taken[i]) free.push_back(static_cast<int>(i));
    }
    const int rows = static_cast<int>(free.size());
    std::vector<double> costs;
    costs.reserve(free.size() * static_cast<std::size_t>(truthCount > 0 ? truthCount : 0));
    for (int p : free) {
        for (int t = 0; t < truthCount; ++t) costs.push_back(cost(p, t));
    }
    const std::vector<int> match = assignGated(costs, rows, truthCount);
    std::vector<MatchedPair> pairs;
    for (int r = 0; r < rows; ++r) {
        const int t = match[static_cast<std::size_t>(r)];
        if (t < 0) continue;
        const int p = free[static_cast<std::size_t>(r)];
        taken[static_cast<std::size_t>(p)] = true;
        pairs.push_back({p, t, costs[static_cast<std::size_t>(r) * static_cast<std::size_t>(truthCount) +
                                      static_cast<std::size_t>(t)]});
    }
    return pairs;
}

}  // namespace pickline
