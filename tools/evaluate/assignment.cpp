#include "tools/evaluate/assignment.hpp"

#include <cmath>
#include <cstddef>
#include <limits>

namespace pickline {
namespace {

std::size_t idx(int i) { return static_cast<std::size_t>(i); }

// Square cost matrix: allowed pairs keep their cost; forbidden and padding pairs cost `forbidden`,
// which exceeds the sum of any n allowed costs, so the minimum total first minimises the number of
// forbidden pairs used (i.e. maximises the number of allowed matches) and then their cost.
std::vector<double> squareCosts(const std::vector<double>& cost, int rows, int cols, int n) {
    double largest = 0.0;
    for (double c : cost) {
        if (std::isfinite(c) && std::fabs(c) > largest) largest = std::fabs(c);
    }
    const double forbidden = (largest + 1.0) * 2.0 * static_cast<double>(n + 1);
    std::vector<double> square(idx(n) * idx(n), forbidden);
    for (int r = 0; r < rows; ++r) {
        for (int c = 0; c < cols; ++c) {
            const double v = cost[idx(r) * idx(cols) + idx(c)];
            if (std::isfinite(v)) square[idx(r) * idx(n) + idx(c)] = v;
        }
    }
    return square;
}

// Kuhn-Munkres with row and column potentials; rows and columns 1..n, column 0 is the sentinel.
// Returns the row assigned to each column (index 0 unused).
std::vector<int> hungarian(const std::vector<double>& a, int n) {
    const double inf = std::numeric_limits<double>::infinity();
    std::vector<double> rowPot(idx(n) + 1, 0.0);
    std::vector<double> colPot(idx(n) + 1, 0.0);
    std::vector<int> rowOfCol(idx(n) + 1, 0);
    std::vector<int> previous(idx(n) + 1, 0);
    for (int row = 1; row <= n; ++row) {
        rowOfCol[0] = row;
        int col0 = 0;
        std::vector<double> slack(idx(n) + 1, inf);
        std::vector<bool> visited(idx(n) + 1, false);
        do {
            visited[idx(col0)] = true;
            const int r0 = rowOfCol[idx(col0)];
            double delta = inf;
            int col1 = 0;
            for (int c = 1; c <= n; ++c) {
                if (visited[idx(c)]) continue;
                const double reduced =
                    a[idx(r0 - 1) * idx(n) + idx(c - 1)] - rowPot[idx(r0)] - colPot[idx(c)];
                if (reduced < slack[idx(c)]) {
                    slack[idx(c)] = reduced;
                    previous[idx(c)] = col0;
                }
                if (slack[idx(c)] < delta) {
                    delta = slack[idx(c)];
                    col1 = c;
                }
            }
            for (int c = 0; c <= n; ++c) {
                if (visited[idx(c)]) {
                    rowPot[idx(rowOfCol[idx(c)])] += delta;
                    colPot[idx(c)] -= delta;
                } else {
                    slack[idx(c)] -= delta;
                }
            }
            col0 = col1;
        } while (rowOfCol[idx(col0)] != 0);
        do {  // augment along the alternating path back to the sentinel
            const int col1 = previous[idx(col0)];
            rowOfCol[idx(col0)] = rowOfCol[idx(col1)];
            col0 = col1;
        } while (col0 != 0);
    }
    return rowOfCol;
}

}  // namespace

std::vector<int> assignGated(const std::vector<double>& cost, int rows, int cols) {
    std::vector<int> match(idx(rows > 0 ? rows : 0), -1);
    if (rows <= 0 || cols <= 0) return match;
    const int n = rows > cols ? rows : cols;
    const std::vector<int> rowOfCol = hungarian(squareCosts(cost, rows, cols, n), n);
    for (int c = 1; c <= n; ++c) {
        const int r = rowOfCol[idx(c)] - 1;
        if (r < rows && c - 1 < cols && std::isfinite(cost[idx(r) * idx(cols) + idx(c - 1)])) {
            match[idx(r)] = c - 1;
        }
    }
    return match;
}

}  // namespace pickline
