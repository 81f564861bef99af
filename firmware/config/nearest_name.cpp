#include "firmware/config/nearest_name.hpp"

#include <algorithm>
#include <vector>

namespace pickline {

std::size_t editDistance(std::string_view a, std::string_view b) {
    // Two rows of the dynamic-programming table, iteratively.
    std::vector<std::size_t> previous(b.size() + 1);
    std::vector<std::size_t> current(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) {
        previous[j] = j;
    }
    for (std::size_t i = 1; i <= a.size(); ++i) {
        current[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const std::size_t substitute = previous[j - 1] + (a[i - 1] == b[j - 1] ? 0u : 1u);
            current[j] = std::min({previous[j] + 1, current[j - 1] + 1, substitute});
        }
        std::swap(previous, current);
    }
    return previous[b.size()];
}

std::size_t nearestName(std::string_view word, std::span<const std::string_view> candidates) {
    const std::size_t allowed = std::max<std::size_t>(2, word.size() / 3);
    std::size_t best = kNoNearestName;
    std::size_t bestDistance = allowed + 1;
    for (std::size_t i = 0; i < candidates.size(); ++i) {
        const std::string_view c = candidates[i];
        const bool prefix = word.size() >= 3 && (c.starts_with(word) || word.starts_with(c));
        const std::size_t d = prefix ? 1 : editDistance(word, c);
        if (d < bestDistance) {
            best = i;
            bestDistance = d;
        }
    }
    return best;
}

}  // namespace pickline
