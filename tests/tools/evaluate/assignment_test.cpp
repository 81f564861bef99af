#include "tools/evaluate/assignment.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "algorithms/core/random.hpp"

namespace pickline {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Score {
    int pairs = 0;
    double cost = 0.0;
};

Score scoreOf(const std::vector<double>& cost, int cols, const std::vector<int>& match) {
    Score s;
    std::vector<bool> used(static_cast<std::size_t>(cols), false);
    for (std::size_t r = 0; r < match.size(); ++r) {
        const int c = match[r];
        if (c < 0) continue;
        EXPECT_FALSE(used[static_cast<std::size_t>(c)]) << "column used twice";
        used[static_cast<std::size_t>(c)] = true;
        const double v = cost[r * static_cast<std::size_t>(cols) + static_cast<std::size_t>(c)];
        EXPECT_TRUE(std::isfinite(v)) << "a refused pair was matched";
        ++s.pairs;
        s.cost += v;
    }
    return s;
}

// Exhaustive search over every partial one-to-one assignment: most pairs, then least cost.
Score bruteForce(const std::vector<double>& cost, int rows, int cols) {
    Score best;
    std::vector<int> choice(static_cast<std::size_t>(rows), -1);
    // Odometer over choice[r] in -1..cols-1 (no recursion).
    while (true) {
        std::vector<bool> used(static_cast<std::size_t>(cols), false);
        bool valid = true;
        Score s;
        for (int r = 0; r < rows && valid; ++r) {
            const int c = choice[static_cast<std::size_t>(r)];
            if (c < 0) continue;
            const double v = cost[static_cast<std::size_t>(r * cols + c)];
            valid = !used[static_cast<std::size_t>(c)] && std::isfinite(v);
            used[static_cast<std::size_t>(c)] = true;
            ++s.pairs;
            s.cost += v;
        }
        if (valid && (s.pairs > best.pairs || (s.pairs == best.pairs && s.cost < best.cost))) {
            best = s;
        }
        int r = 0;
        while (r < rows && ++choice[static_cast<std::size_t>(r)] == cols) {
            choice[static_cast<std::size_t>(r)] = -1;
            ++r;
        }
        if (r == rows) break;
    }
    return best;
}

TEST(Assignment, EmptySidesGiveNoPairs) {
    EXPECT_TRUE(assignGated({}, 0, 3).empty());
    const std::vector<int> none = assignGated({}, 2, 0);
    EXPECT_EQ(none, (std::vector<int>{-1, -1}));
}

TEST(Assignment, TakesTheCheaperOfTwoClaims) {
    // Two predictions near truth 0; the nearer one gets it, the other stays unmatched.
    const std::vector<double> cost = {5.0, 2.0};  // 2 rows x 1 col
    EXPECT_EQ(assignGated(cost, 2, 1), (std::vector<int>{-1, 0}));
}

TEST(Assignment, PrefersMorePairsOverLowerCost) {
    // Greedy would give row 0 -> col 0 (cost 1) and leave row 1 unmatched.
    const std::vector<double> cost = {1.0, 3.0,
                                      2.0, kInf};
    EXPECT_EQ(assignGated(cost, 2, 2), (std::vector<int>{1, 0}));
}

TEST(Assignment, RefusedPairsAreNeverMatched) {
    const std::vector<double> cost = {kInf, kInf, kInf};
    EXPECT_EQ(assignGated(cost, 1, 3), (std::vector<int>{-1}));
}

TEST(Assignment, MatchesExhaustiveSearchOnRandomMatrices) {
    Random random(1234);
    for (int trial = 0; trial < 400; ++trial) {
        const int rows = 1 + static_cast<int>(random.below(5));
        const int cols = 1 + static_cast<int>(random.below(5));
        std::vector<double> cost;
        for (int i = 0; i < rows * cols; ++i) {
            const bool refused = random.below(3) == 0;
            // Integer costs make ties frequent, which is where tie-breaking bugs hide.
            cost.push_back(refused ? kInf : static_cast<double>(random.below(10)));
        }
        const std::vector<int> match = assignGated(cost, rows, cols);
        ASSERT_EQ(match.size(), static_cast<std::size_t>(rows));
        const Score got = scoreOf(cost, cols, match);
        const Score want = bruteForce(cost, rows, cols);
        ASSERT_EQ(got.pairs, want.pairs) << "trial " << trial;
        ASSERT_DOUBLE_EQ(got.cost, want.cost) << "trial " << trial;
        EXPECT_EQ(assignGated(cost, rows, cols), match) << "not deterministic";
    }
}

}  // namespace
}  // namespace pickline
