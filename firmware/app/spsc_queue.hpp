// A single-producer single-consumer queue of slot indices (ETL's queue_spsc_atomic habit):
// storage carved from the arena at configure, push() and pop() return false when full / empty
// and never block, allocate or take a lock. One thread pushes, one other thread pops.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <span>

#include "algorithms/core/arena.hpp"
#include "algorithms/core/error.hpp"

namespace pickline {

class SpscIndexQueue {
public:
    SpscIndexQueue() noexcept = default;
    SpscIndexQueue(const SpscIndexQueue&) = delete;
    SpscIndexQueue& operator=(const SpscIndexQueue&) = delete;

    // Holds up to `capacity` indices. Not thread-safe: call before either thread runs.
    Status configure(std::size_t capacity, Arena& arena, const char* name) noexcept {
        if (capacity == 0) {
            return PICKLINE_FAIL(ErrorCode::kInvalidArgument, "%s: capacity must be positive", name);
        }
        // One spare cell tells full from empty without a shared counter.
        auto cells = arena.allocate<std::uint32_t>(capacity + 1, name);
        if (!cells) return std::unexpected(cells.error());
        cells_ = *cells;
        head_.store(0, std::memory_order_relaxed);
        tail_.store(0, std::memory_order_relaxed);
        return {};
    }

    // Producer only.
    bool push(std::uint32_t index) noexcept {
        const std::size_t tail = tail_.load(std::memory_order_relaxed);
        const std::size_t next = advance(tail);
        if (next == head_.load(std::memory_order_acquire)) return false;  // full
        cells_[tail] = index;
        tail_.store(next, std::memory_order_release);
        return true;
    }

    // Consumer only.
    bool pop(std::uint32_t& index) noexcept {
        const std::size_t head = head_.load(std::memory_order_relaxed);
        if (head == tail_.load(std::memory_order_acquire)) return false;  // empty
        index = cells_[head];
        head_.store(advance(head), std::memory_order_release);
        return true;
    }

    // Exact only when neither thread is running; a snapshot otherwise.
    std::size_t size() const noexcept {
        const std::size_t head = head_.load(std::memory_order_acquire);
        const std::size_t tail = tail_.load(std::memory_order_acquire);
        return tail >= head ? tail - head : tail + cells_.size() - head;
    }
    bool empty() const noexcept { return size() == 0; }
    std::size_t capacity() const noexcept { return cells_.empty() ? 0 : cells_.size() - 1; }

private:
    std::size_t advance(std::size_t i) const noexcept { return i + 1 == cells_.size() ? 0 : i + 1; }

    std::span<std::uint32_t> cells_;
    alignas(64) std::atomic<std::size_t> head_{0};  // consumer's; own cache line, no false sharing
    alignas(64) std::atomic<std::size_t> tail_{0};  // producer's
};

}  // namespace pickline
