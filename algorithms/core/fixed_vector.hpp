// A vector over memory it does not own (an arena span), with a capacity fixed at construction.
// push_back() returns false when full and counts the overflow, so a full buffer is a reported
// condition, never growth and never a crash. Functions take FixedVector<T>& without knowing
// the capacity.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <type_traits>

namespace pickline {

template <typename T>
class FixedVector {
    static_assert(std::is_trivially_copyable_v<T>, "FixedVector holds plain data");

public:
    FixedVector() noexcept = default;
    explicit FixedVector(std::span<T> storage) noexcept : data_(storage.data()), capacity_(storage.size()) {}

    bool push_back(const T& value) noexcept {
        if (size_ == capacity_) {
            ++overflow_;
            return false;
        }
        data_[size_++] = value;
        return true;
    }
    void pop_back() noexcept {
        if (size_ > 0) {
            --size_;
        }
    }
    // Shrinks (never grows) to n elements.
    void truncate(std::size_t n) noexcept {
        if (n < size_) {
            size_ = n;
        }
    }
    // Empties and forgets the overflow count (start of a frame).
    void clear() noexcept {
        size_ = 0;
        overflow_ = 0;
    }

    T& operator[](std::size_t i) noexcept { return data_[i]; }
    const T& operator[](std::size_t i) const noexcept { return data_[i]; }
    T& back() noexcept { return data_[size_ - 1]; }
    const T& back() const noexcept { return data_[size_ - 1]; }
    T* begin() noexcept { return data_; }
    T* end() noexcept { return data_ + size_; }
    const T* begin() const noexcept { return data_; }
    const T* end() const noexcept { return data_ + size_; }
    T* data() noexcept { return data_; }
    const T* data() const noexcept { return data_; }

    std::size_t size() const noexcept { return size_; }
    std::size_t capacity() const noexcept { return capacity_; }
    bool empty() const noexcept { return size_ == 0; }
    bool full() const noexcept { return size_ == capacity_; }
    // How many push_back() calls were refused since the last clear().
    std::uint64_t overflowCount() const noexcept { return overflow_; }
    std::span<T> span() noexcept { return {data_, size_}; }
    std::span<const T> span() const noexcept { return {data_, size_}; }

private:
    T* data_ = nullptr;
    std::size_t size_ = 0;
    std::size_t capacity_ = 0;
    std::uint64_t overflow_ = 0;
};

}  // namespace pickline
