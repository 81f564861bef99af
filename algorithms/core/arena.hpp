// The one allocation of the firmware. At start-up every stage carves the buffers it needs out of
// the arena (configure); after that the per-frame path only uses those spans. A request beyond
// the capacity is an error naming the buffer and the sizes.
//
// Two regions: persistent buffers carved before freeze(), and per-frame scratch carved after it
// and released all at once by resetFrame().
//
// A sizing arena (Arena::sizing()) has no memory: it only adds up requests, so that the firmware
// can run every configure() once to learn the exact size, then allocate that and configure again.
// Spans from a sizing arena have a null data pointer; configure() must not write through them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <type_traits>

#include "algorithms/core/error.hpp"

namespace pickline {

class Arena {
public:
    static constexpr std::size_t kDefaultAlignment = 64;  // a cache line; NEON needs 16

    // Allocates `capacityBytes` once (aligned to kDefaultAlignment).
    static Expected<Arena> create(std::size_t capacityBytes) noexcept;
    // Counts requests without memory; see the header comment.
    static Arena sizing() noexcept;

    Arena(Arena&&) noexcept = default;
    Arena& operator=(Arena&&) noexcept = default;
    Arena(const Arena&) = delete;
    Arena& operator=(const Arena&) = delete;
    ~Arena() = default;

    // `count` objects of T, value-initialised, aligned to max(alignof(T), alignment).
    // `name` names the buffer in the error ("dbscan.neighbours: needs 4096 bytes, 1024 free of 65536").
    template <typename T>
    Expected<std::span<T>> allocate(std::size_t count, const char* name,
                                    std::size_t alignment = kDefaultAlignment) noexcept {
        static_assert(std::is_trivially_destructible_v<T>,
                      "arena memory is never destroyed object by object");
        if (count > SIZE_MAX / sizeof(T)) {
            return PICKLINE_FAIL(ErrorCode::kCapacity, "%s: %zu elements of %zu bytes overflow",
                                 name, count, sizeof(T));
        }
        const std::size_t align = alignment > alignof(T) ? alignment : alignof(T);
        auto raw = allocateBytes(count * sizeof(T), align, name);
        if (!raw) {
            return std::unexpected(raw.error());
        }
        if (*raw == nullptr) {
            return std::span<T>(static_cast<T*>(nullptr), count);
        }
        T* first = static_cast<T*>(*raw);
        for (std::size_t i = 0; i < count; ++i) {
            new (first + i) T();
        }
        return std::span<T>(first, count);
    }

    // Raw, uninitialised bytes.
    Expected<void*> allocateBytes(std::size_t bytes, std::size_t alignment,
                                  const char* name) noexcept;

    // Ends the persistent region: later allocations are per-frame scratch.
    void freeze() noexcept { frameBase_ = used_; }
    // Releases all per-frame scratch.
    void resetFrame() noexcept { used_ = frameBase_; }

    bool isSizing() const noexcept { return base_ == nullptr; }
    std::size_t capacity() const noexcept { return capacity_; }
    std::size_t used() const noexcept { return used_; }
    std::size_t highWater() const noexcept { return highWater_; }
    std::size_t persistentBytes() const noexcept { return frameBase_; }

private:
    struct FreeDeleter {
        void operator()(std::byte* p) const noexcept;
    };
    Arena(std::unique_ptr<std::byte, FreeDeleter> memory, std::size_t capacity) noexcept;

    std::unique_ptr<std::byte, FreeDeleter> memory_;
    std::byte* base_ = nullptr;
    std::size_t capacity_ = 0;
    std::size_t used_ = 0;
    std::size_t frameBase_ = 0;
    std::size_t highWater_ = 0;
};

}  // namespace pickline
