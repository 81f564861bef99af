// Per-stage timing over a whole run: count, min, median, p99, max of each stage's µs.
//
// Each stage keeps a log-linear histogram carved from the arena (HdrHistogram's idea): exact
// 1 µs buckets below kExact_us, then 2^kSubBits buckets per power of two, so a percentile is
// within 1/2^(kSubBits+1) (1.6 %) of the true sample while memory stays fixed however long the
// run. min and max are exact. Percentiles are nearest-rank: the smallest recorded value with at
// least ceil(q * count) samples at or below it, reported as its bucket's midpoint clamped to
// [min, max].
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "algorithms/core/arena.hpp"
#include "algorithms/core/error.hpp"
#include "firmware/app/stage_timer.hpp"

namespace pickline {

struct StageStats {
    const char* name = nullptr;
    std::uint64_t count = 0;
    std::int64_t min_us = 0;
    std::int64_t median_us = 0;
    std::int64_t p99_us = 0;
    std::int64_t max_us = 0;
};

struct FrameCounts {
    std::uint64_t captured = 0;  // frames the source delivered (good or failed)
    std::uint64_t processed = 0; // frames the pipeline finished (a targets line each)
    std::uint64_t errors = 0;    // processed frames with status error
    std::uint64_t dropped = 0;   // captured frames thrown away because the ring was full
    std::uint64_t skipped = 0;   // captured frames not processed: paused, or no trigger for them
};

class StageProfiler {
public:
    static constexpr int kMaxStages = 24;
    static constexpr std::int64_t kExact_us = 1024;
    static constexpr int kSubBits = 5;
    static constexpr std::size_t kBuckets = 2720;  // 1024 exact + 53 octaves (2^10 .. 2^62) * 32

    Status configure(Arena& arena) noexcept;

    // Adds one sample of stage `name` (a string literal; stages are told apart by content).
    // False, and counted, when kMaxStages different stages exist already.
    bool add(const char* name, std::int64_t elapsed_us) noexcept;
    void add(const StageTimer& timer) noexcept;

    int stageCount() const noexcept { return stageCount_; }
    StageStats stats(int stage) const noexcept;
    std::uint64_t overflow() const noexcept { return overflow_; }

    // {"stages": {...}, "frames": {...}} into `out`; returns the length, or 0 if it did not fit.
    std::size_t formatJson(char* out, std::size_t size, const FrameCounts& frames) const noexcept;

    static std::size_t bucketOf(std::int64_t us) noexcept;
    static std::int64_t bucketLow(std::size_t bucket) noexcept;
    static std::int64_t bucketWidth(std::size_t bucket) noexcept;

private:
    struct Stage {
        const char* name = nullptr;
        std::uint64_t count = 0;
        std::int64_t min_us = 0;
        std::int64_t max_us = 0;
        std::span<std::uint32_t> buckets;
    };
    std::int64_t percentile(const Stage& s, std::uint64_t rank) const noexcept;

    Stage stages_[kMaxStages];
    int stageCount_ = 0;
    std::uint64_t overflow_ = 0;
    std::span<std::uint32_t> storage_;
};

}  // namespace pickline
