// A structure-of-arrays float32 point cloud with a fixed capacity, in millimetres. Each point
// remembers the pixel it came from (row-major index in its source image) so that stages can go
// back from 3D to the image. Memory comes from the arena; the cloud never grows.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "algorithms/core/arena.hpp"
#include "algorithms/core/error.hpp"

namespace pickline {

class PointCloud {
public:
    PointCloud() noexcept = default;

    // Carves x, y, z and pixel arrays for `capacity` points from the arena.
    static Expected<PointCloud> create(Arena& arena, std::size_t capacity, const char* name) noexcept;

    bool push(float x_mm, float y_mm, float z_mm, std::uint32_t pixel) noexcept {
        if (size_ == capacity_) {
            ++overflow_;
            return false;
        }
        x_[size_] = x_mm;
        y_[size_] = y_mm;
        z_[size_] = z_mm;
        pixel_[size_] = pixel;
        ++size_;
        return true;
    }
    void clear() noexcept {
        size_ = 0;
        overflow_ = 0;
    }

    std::size_t size() const noexcept { return size_; }
    std::size_t capacity() const noexcept { return capacity_; }
    bool empty() const noexcept { return size_ == 0; }
    std::uint64_t overflowCount() const noexcept { return overflow_; }

    float* x() noexcept { return x_; }
    float* y() noexcept { return y_; }
    float* z() noexcept { return z_; }
    std::uint32_t* pixel() noexcept { return pixel_; }
    const float* x() const noexcept { return x_; }
    const float* y() const noexcept { return y_; }
    const float* z() const noexcept { return z_; }
    const std::uint32_t* pixel() const noexcept { return pixel_; }

private:
    float* x_ = nullptr;
    float* y_ = nullptr;
    float* z_ = nullptr;
    std::uint32_t* pixel_ = nullptr;
    std::size_t size_ = 0;
    std::size_t capacity_ = 0;
    std::uint64_t overflow_ = 0;
};

}  // namespace pickline
