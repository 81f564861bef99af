// What a profile produced for one frame, as the targets line (REPLAY-FORMAT.md "Targets") writes
// it: picking lines, fruit poses, bunches, and a short human summary for the console line.
// Lists are bounded by the configuration's limits and carved from the arena.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include <Eigen/Core>

#include "algorithms/core/arena.hpp"
#include "algorithms/core/error.hpp"
#include "algorithms/core/targets.hpp"

namespace pickline {

// Which lists a profile fills: their keys appear in every targets line, the others never.
enum TargetKind : unsigned {
    kTargetLines = 1u << 0,
    kTargetFruits = 1u << 1,
    kTargetBunches = 1u << 2,
};

// A bounded list over arena memory for target types (Eigen members are not trivially copyable,
// which FixedVector requires). push() returns false when full and counts the overflow.
template <typename T>
class TargetList {
public:
    Status configure(std::size_t capacity, Arena& arena, const char* name) noexcept {
        auto storage = arena.allocate<T>(capacity, name);
        if (!storage) return std::unexpected(storage.error());
        items_ = *storage;
        clear();
        return {};
    }
    bool push(const T& item) noexcept {
        if (size_ == items_.size()) {
            ++overflow_;
            return false;
        }
        items_[size_++] = item;
        return true;
    }
    void clear() noexcept {
        size_ = 0;
        overflow_ = 0;
    }
    std::size_t size() const noexcept { return size_; }
    std::size_t capacity() const noexcept { return items_.size(); }
    std::uint64_t overflowCount() const noexcept { return overflow_; }
    const T& operator[](std::size_t i) const noexcept { return items_[i]; }
    T& operator[](std::size_t i) noexcept { return items_[i]; }

private:
    std::span<T> items_;
    std::size_t size_ = 0;
    std::uint64_t overflow_ = 0;
};

struct FrameTargets {
    static constexpr std::size_t kSummaryBytes = 256;

    TargetList<PickingLine> lines;
    TargetList<FruitPose> fruits;
    TargetList<BunchTarget> bunches;
    char summary[kSummaryBytes] = {};  // what was found, for the console line ("3 lines, 12 fruits")

    void clear() noexcept {
        lines.clear();
        fruits.clear();
        bunches.clear();
        summary[0] = '\0';
    }
};

}  // namespace pickline
