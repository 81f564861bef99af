#include "firmware/app/stage_profiler.hpp"

#include "firmware/app/text_buffer.hpp"

#include <bit>
#include <cstring>

namespace pickline {

namespace {

constexpr int kExactBits = 10;
static_assert(StageProfiler::kExact_us == (std::int64_t{1} << kExactBits));
static_assert(StageProfiler::kBuckets ==
              static_cast<std::size_t>(StageProfiler::kExact_us) + (63 - kExactBits) * (1u << StageProfiler::kSubBits));

}  // namespace

std::size_t StageProfiler::bucketOf(std::int64_t us) noexcept {
    if (us < 0) us = 0;
    if (us < kExact_us) return static_cast<std::size_t>(us);
    const auto v = static_cast<std::uint64_t>(us);
    const int e = 63 - std::countl_zero(v);  // floor(log2 v), 10..62
    const auto sub = static_cast<std::size_t>((v >> (e - kSubBits)) & ((1u << kSubBits) - 1));
    return static_cast<std::size_t>(kExact_us) +
           static_cast<std::size_t>(e - kExactBits) * (std::size_t{1} << kSubBits) + sub;
}

std::int64_t StageProfiler::bucketLow(std::size_t bucket) noexcept {
    if (bucket < static_cast<std::size_t>(kExact_us)) return static_cast<std::int64_t>(bucket);
    const std::size_t rest = bucket - static_cast<std::size_t>(kExact_us);
    const int e = kExactBits + static_cast<int>(rest >> kSubBits);
    const auto sub = static_cast<std::int64_t>(rest & ((1u << kSubBits) - 1));
    return ((std::int64_t{1} << kSubBits) + sub) << (e - kSubBits);
}

std::int64_t StageProfiler::bucketWidth(std::size_t bucket) noexcept {
    if (bucket < static_cast<std::size_t>(kExact_us)) return 1;
    const int e = kExactBits + static_cast<int>((bucket - static_cast<std::size_t>(kExact_us)) >> kSubBits);
    return std::int64_t{1} << (e - kSubBits);
}

Status StageProfiler::configure(Arena& arena) noexcept {
    auto storage = arena.allocate<std::uint32_t>(kBuckets * kMaxStages, "profiler.histograms");
    if (!storage) return std::unexpected(storage.error());
    storage_ = *storage;
    stageCount_ = 0;
    overflow_ = 0;
    for (Stage& s : stages_) s = Stage{};
    return {};
}

bool StageProfiler::add(const char* name, std::int64_t elapsed_us) noexcept {
    if (storage_.data() == nullptr) return false;  // not configured, or a sizing pass
    if (elapsed_us < 0) elapsed_us = 0;
    Stage* stage = nullptr;
    for (int i = 0; i < stageCount_ && stage == nullptr; ++i) {
        if (stages_[i].name == name || std::strcmp(stages_[i].name, name) == 0) stage = &stages_[i];
    }
    if (stage == nullptr) {
        if (stageCount_ == kMaxStages) {
            ++overflow_;
            return false;
        }
        stage = &stages_[stageCount_];
        stage->name = name;
        stage->buckets = storage_.subspan(static_cast<std::size_t>(stageCount_) * kBuckets, kBuckets);
        ++stageCount_;
    }
    if (stage->count == 0 || elapsed_us < stage->min_us) stage->min_us = elapsed_us;
    if (stage->count == 0 || elapsed_us > stage->max_us) stage->max_us = elapsed_us;
    ++stage->count;
    ++stage->buckets[bucketOf(elapsed_us)];
    return true;
}

void StageProfiler::add(const StageTimer& timer) noexcept {
    for (int i = 0; i < timer.count(); ++i) add(timer.name(i), timer.us(i));
}

std::int64_t StageProfiler::percentile(const Stage& s, std::uint64_t rank) const noexcept {
    std::uint64_t seen = 0;
    for (std::size_t b = 0; b < kBuckets; ++b) {
        seen += s.buckets[b];
        if (seen >= rank) {
            const std::int64_t mid = bucketLow(b) + bucketWidth(b) / 2;
            return mid < s.min_us ? s.min_us : (mid > s.max_us ? s.max_us : mid);
        }
    }
    return s.max_us;
}

StageStats StageProfiler::stats(int stage) const noexcept {
    const Stage& s = stages_[stage];
    StageStats out;
    out.name = s.name;
    out.count = s.count;
    if (s.count == 0) return out;
    out.min_us = s.min_us;
    out.max_us = s.max_us;
    out.median_us = percentile(s, (s.count + 1) / 2);          // ceil(0.5 n)
    out.p99_us = percentile(s, (s.count * 99 + 99) / 100);     // ceil(0.99 n)
    return out;
}

std::size_t StageProfiler::formatJson(char* out, std::size_t size, const FrameCounts& frames) const noexcept {
    if (size == 0) return 0;
    TextBuffer a(out, size);
    a.append("{\"stages\": {");
    for (int i = 0; i < stageCount_; ++i) {
        const StageStats s = stats(i);
        a.append("%s\"%s\": {\"count\": %llu, \"min_us\": %lld, \"median_us\": %lld, \"p99_us\": %lld, "
              "\"max_us\": %lld}",
              i == 0 ? "" : ", ", s.name, static_cast<unsigned long long>(s.count),
              static_cast<long long>(s.min_us), static_cast<long long>(s.median_us),
              static_cast<long long>(s.p99_us), static_cast<long long>(s.max_us));
    }
    a.append("}, \"frames\": {\"captured\": %llu, \"processed\": %llu, \"errors\": %llu, \"dropped\": %llu}}\n",
          static_cast<unsigned long long>(frames.captured), static_cast<unsigned long long>(frames.processed),
          static_cast<unsigned long long>(frames.errors), static_cast<unsigned long long>(frames.dropped));
    return a.overflow() ? 0 : a.size();
}

}  // namespace pickline
