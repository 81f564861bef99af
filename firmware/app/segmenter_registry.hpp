// Segmenters by configuration kind. The table is generated from segmenter_list.inc.
#pragma once

#include <memory>

#include "algorithms/core/error.hpp"
#include "algorithms/segmentation/segmenter.hpp"
#include "firmware/app/profile_settings.hpp"
#include "firmware/config/config.hpp"

namespace pickline {

using SegmenterFactory = Expected<std::unique_ptr<Segmenter>> (*)(const Config& config,
                                                                   const ProfileSettings& settings);

struct SegmenterEntry {
    SegmenterKind kind;
    const char* summary;  // one line for --help
    SegmenterFactory make;
};

// Start-up only. Null for `truth` (no segmenter runs); an error when the kind is not built in or
// its model cannot be loaded.
Expected<std::unique_ptr<Segmenter>> makeSegmenter(const Config& config, const ProfileSettings& settings);

// The built-in segmenters, for --help.
const SegmenterEntry* segmenterEntries(std::size_t& count) noexcept;

}  // namespace pickline
