#include "firmware/app/segmenter_registry.hpp"

#include <iterator>

#include "firmware/app/command_line.hpp"

namespace pickline {

#define PICKLINE_SEGMENTER(kind, factory, summary) \
    Expected<std::unique_ptr<Segmenter>> factory(const Config& config, const ProfileSettings& settings);
#include "firmware/app/segmenter_list.inc"
#undef PICKLINE_SEGMENTER

namespace {

#define PICKLINE_SEGMENTER(kind, factory, summary) SegmenterEntry{kind, summary, &factory},
constexpr SegmenterEntry kSegmenters[] = {
#include "firmware/app/segmenter_list.inc"
    SegmenterEntry{SegmenterKind::kTruth, "the replay folder's truth labels (no segmenter)", nullptr},
};
#undef PICKLINE_SEGMENTER

}  // namespace

const SegmenterEntry* segmenterEntries(std::size_t& count) noexcept {
    count = std::size(kSegmenters);
    return kSegmenters;
}

Expected<std::unique_ptr<Segmenter>> makeSegmenter(const Config& config, const ProfileSettings& settings) {
    const SegmenterKind kind = config.pipeline.segmenter;
    if (kind == SegmenterKind::kTruth) return std::unique_ptr<Segmenter>{};
    for (const SegmenterEntry& e : kSegmenters) {
        if (e.kind == kind && e.make != nullptr) return e.make(config, settings);
    }
    return PICKLINE_FAIL(ErrorCode::kNotFound, "%s: segmenter %s is not built into this pickline",
                         config.sourceName.c_str(), segmenterName(kind));
}

}  // namespace pickline
