#include "algorithms/core/arena.hpp"

#include <cstdlib>
#include <cstring>

namespace pickline {

void Arena::FreeDeleter::operator()(std::byte* p) const noexcept { std::free(p); }

Arena::Arena(std::unique_ptr<std::byte, FreeDeleter> memory, std::size_t capacity) noexcept
    : memory_(std::move(memory)), base_(memory_.get()), capacity_(capacity) {}

Expected<Arena> Arena::create(std::size_t capacityBytes) noexcept {
    if (capacityBytes == 0) {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument, "arena: capacity must be positive");
    }
    const std::size_t rounded =
        (capacityBytes + kDefaultAlignment - 1) / kDefaultAlignment * kDefaultAlignment;
    void* p = std::aligned_alloc(kDefaultAlignment, rounded);
    if (p == nullptr) {
        return PICKLINE_FAIL(ErrorCode::kCapacity, "arena: the system refused %zu bytes", rounded);
    }
    // Touch every page now so the per-frame path never takes a first-use page fault.
    std::memset(p, 0, rounded);
    return Arena(std::unique_ptr<std::byte, FreeDeleter>(static_cast<std::byte*>(p)), rounded);
}

Arena Arena::sizing() noexcept {
    return Arena(std::unique_ptr<std::byte, FreeDeleter>(), SIZE_MAX);
}

Expected<void*> Arena::allocateBytes(std::size_t bytes, std::size_t alignment,
                                     const char* name) noexcept {
    if (alignment == 0 || (alignment & (alignment - 1)) != 0 || alignment > kDefaultAlignment) {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument,
                             "%s: alignment %zu is not a power of two up to %zu", name, alignment,
                             kDefaultAlignment);
    }
    // Offsets are aligned relative to the base, which is kDefaultAlignment-aligned, so the sizing
    // pass and the real pass agree on every offset and on the total.
    const std::size_t start = (used_ + alignment - 1) & ~(alignment - 1);
    if (start < used_ || start > capacity_ || bytes > capacity_ - start) {
        const std::size_t freeBytes = capacity_ > used_ ? capacity_ - used_ : 0;
        return PICKLINE_FAIL(ErrorCode::kCapacity,
                             "%s: needs %zu bytes, %zu free of %zu in the arena", name, bytes,
                             freeBytes, capacity_);
    }
    used_ = start + bytes;
    if (used_ > highWater_) {
        highWater_ = used_;
    }
    if (base_ == nullptr) {
        return static_cast<void*>(nullptr);
    }
    return static_cast<void*>(base_ + start);
}

}  // namespace pickline
