// "Did you mean ...?": the known name closest to a mistyped one.
#pragma once

#include <cstddef>
#include <span>
#include <string_view>

namespace pickline {

inline constexpr std::size_t kNoNearestName = static_cast<std::size_t>(-1);

// Edit distance (insertions, deletions, substitutions) between two names. Start-up only.
std::size_t editDistance(std::string_view a, std::string_view b);

// Index of the candidate nearest to `word`, or kNoNearestName when none is close enough to be a
// likely typo: within a third of the word's length (at least 2 edits), or one a prefix of the
// other ("max_depth" for "max_depth_mm"). Ties go to the earlier candidate.
std::size_t nearestName(std::string_view word, std::span<const std::string_view> candidates);

}  // namespace pickline
