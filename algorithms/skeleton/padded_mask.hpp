// A binary mask with a one-pixel background frame, so that 8-neighbourhood reads need no bounds
// checks. Bit 0 of a byte is the pixel; stages may keep marks in the other bits. The memory comes
// from the arena at configure(); each load() lays out the frame for that image's size.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "algorithms/core/arena.hpp"
#include "algorithms/core/error.hpp"
#include "algorithms/core/image_view.hpp"

namespace pickline::skeleton {

class PaddedMask {
public:
    // Room for masks up to maxWidth x maxHeight; `name` names the buffer in arena errors.
    Status configure(int maxWidth, int maxHeight, Arena& arena, const char* name) noexcept;

    // Copies `mask` (non-zero = foreground) in and zeroes the frame. Fails when the mask is larger
    // than configured.
    Status load(ConstLabelView mask, const char* what) noexcept;
    // Writes bit 0 of every pixel to `out` as 0/1; `out` must have the loaded size.
    Status store(LabelView out, const char* what) const noexcept;

    int width() const noexcept { return width_; }
    int height() const noexcept { return height_; }
    std::ptrdiff_t stride() const noexcept { return stride_; }
    // Index of image pixel (x, y) in data().
    std::uint32_t index(int x, int y) const noexcept {
        return static_cast<std::uint32_t>((y + 1) * stride_ + x + 1);
    }
    int xOf(std::uint32_t index) const noexcept {
        return static_cast<int>(static_cast<std::ptrdiff_t>(index) % stride_) - 1;
    }
    int yOf(std::uint32_t index) const noexcept {
        return static_cast<int>(static_cast<std::ptrdiff_t>(index) / stride_) - 1;
    }
    std::uint8_t* data() noexcept { return bytes_.data(); }
    const std::uint8_t* data() const noexcept { return bytes_.data(); }
    // First byte of image row y (the pixel x = 0).
    std::uint8_t* row(int y) noexcept { return bytes_.data() + index(0, y); }
    // Bytes of the padded image of the loaded size.
    std::size_t paddedSize() const noexcept {
        return static_cast<std::size_t>(stride_) * static_cast<std::size_t>(height_ + 2);
    }
    // Largest paddedSize() any load can have.
    std::size_t capacity() const noexcept { return bytes_.size(); }
    int maxWidth() const noexcept { return maxWidth_; }
    int maxHeight() const noexcept { return maxHeight_; }

private:
    std::span<std::uint8_t> bytes_;
    int maxWidth_ = 0;
    int maxHeight_ = 0;
    int width_ = 0;
    int height_ = 0;
    std::ptrdiff_t stride_ = 0;
};

// (maxWidth + 2) * (maxHeight + 2): the capacity every index-sized buffer beside a PaddedMask needs.
std::size_t paddedCapacity(int maxWidth, int maxHeight) noexcept;

// Checks maxWidth/maxHeight of a configure() call.
Status checkMaxSize(int maxWidth, int maxHeight, const char* stage) noexcept;

}  // namespace pickline::skeleton
