// Times the stages of one frame: the profile wraps each stage in begin()/end() (or a ScopedStage),
// the loop adds its own ("capture", "total"). Fixed capacity, no allocation; stage names must be
// string literals (stored by pointer), and they become the keys of "stage_us" in the targets line.
#pragma once

#include <cstdint>

#include "firmware/app/monotonic_clock.hpp"

namespace pickline {

class StageTimer {
public:
    static constexpr int kMaxStages = 16;

    void reset() noexcept {
        count_ = 0;
        overflow_ = 0;
        open_ = nullptr;
    }

    void begin(const char* name) noexcept {
        open_ = name;
        openSince_ns_ = monotonicNs();
    }
    // Records the stage begun last; no-op without a begin().
    void end() noexcept {
        if (open_ == nullptr) return;
        record(open_, (monotonicNs() - openSince_ns_ + 500) / 1000);
        open_ = nullptr;
    }

    // Adds a measured stage; false (and counted) when kMaxStages are recorded already.
    bool record(const char* name, std::int64_t elapsed_us) noexcept {
        if (count_ == kMaxStages) {
            ++overflow_;
            return false;
        }
        names_[count_] = name;
        us_[count_] = elapsed_us;
        ++count_;
        return true;
    }

    int count() const noexcept { return count_; }
    const char* name(int i) const noexcept { return names_[i]; }
    std::int64_t us(int i) const noexcept { return us_[i]; }
    int overflow() const noexcept { return overflow_; }

private:
    const char* names_[kMaxStages] = {};
    std::int64_t us_[kMaxStages] = {};
    int count_ = 0;
    int overflow_ = 0;
    const char* open_ = nullptr;
    std::int64_t openSince_ns_ = 0;
};

// Times the enclosing scope as one stage.
class ScopedStage {
public:
    ScopedStage(StageTimer& timer, const char* name) noexcept : timer_(timer) { timer_.begin(name); }
    ~ScopedStage() { timer_.end(); }
    ScopedStage(const ScopedStage&) = delete;
    ScopedStage& operator=(const ScopedStage&) = delete;

private:
    StageTimer& timer_;
};

}  // namespace pickline
