// Non-owning views over image memory that someone else owns (a frame ring slot, an arena span,
// a decoded PNG). A view carries its size and row stride; wrap() checks them against the buffer.
#pragma once

#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "algorithms/core/error.hpp"

namespace pickline {

struct Rgb8 {
    std::uint8_t r;
    std::uint8_t g;
    std::uint8_t b;
    friend bool operator==(const Rgb8&, const Rgb8&) = default;
};
static_assert(sizeof(Rgb8) == 3, "Rgb8 must be packed as three bytes");

template <typename Pixel>
class ImageView {
public:
    using PixelType = Pixel;

    constexpr ImageView() noexcept = default;

    // Wraps `bufferBytes` of memory at `data` as width x height pixels with rows `strideBytes`
    // apart. Fails when the stride is shorter than a row, is not a whole number of pixels,
    // or the buffer is too small for the last row.
    static Expected<ImageView> wrap(Pixel* data, int width, int height, std::size_t strideBytes,
                                    std::size_t bufferBytes, const char* what = "image") noexcept {
        if (width <= 0 || height <= 0) {
            return PICKLINE_FAIL(ErrorCode::kInvalidArgument, "%s: size %dx%d is not positive",
                                 what, width, height);
        }
        if (data == nullptr) {
            return PICKLINE_FAIL(ErrorCode::kInvalidArgument, "%s: no pixel memory", what);
        }
        const std::size_t rowBytes = static_cast<std::size_t>(width) * sizeof(Pixel);
        if (strideBytes < rowBytes || strideBytes % sizeof(Pixel) != 0) {
            return PICKLINE_FAIL(ErrorCode::kInvalidArgument,
                                 "%s: stride %zu bytes does not hold a row of %d pixels (%zu bytes)",
                                 what, strideBytes, width, rowBytes);
        }
        const std::size_t needed = strideBytes * static_cast<std::size_t>(height - 1) + rowBytes;
        if (bufferBytes < needed) {
            return PICKLINE_FAIL(ErrorCode::kCapacity,
                                 "%s: %dx%d needs %zu bytes, buffer has %zu", what, width, height,
                                 needed, bufferBytes);
        }
        return ImageView(data, width, height, strideBytes);
    }

    // Tightly packed rows; the caller guarantees width * height pixels at data.
    static constexpr ImageView packed(Pixel* data, int width, int height) noexcept {
        return ImageView(data, width, height,
                         static_cast<std::size_t>(width) * sizeof(Pixel));
    }

    constexpr int width() const noexcept { return width_; }
    constexpr int height() const noexcept { return height_; }
    constexpr std::size_t strideBytes() const noexcept { return strideBytes_; }
    constexpr bool empty() const noexcept { return data_ == nullptr || width_ <= 0 || height_ <= 0; }
    constexpr std::size_t pixelCount() const noexcept {
        return static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
    }
    constexpr bool isPacked() const noexcept {
        return strideBytes_ == static_cast<std::size_t>(width_) * sizeof(Pixel);
    }
    constexpr bool contains(int x, int y) const noexcept {
        return x >= 0 && y >= 0 && x < width_ && y < height_;
    }

    Pixel* row(int y) const noexcept {
        using Byte = std::conditional_t<std::is_const_v<Pixel>, const std::byte, std::byte>;
        return reinterpret_cast<Pixel*>(reinterpret_cast<Byte*>(data_) +
                                        static_cast<std::size_t>(y) * strideBytes_);
    }
    Pixel& at(int x, int y) const noexcept { return row(y)[x]; }
    Pixel* data() const noexcept { return data_; }

    // A read-only view of the same pixels.
    operator ImageView<const Pixel>() const noexcept  // NOLINT(google-explicit-constructor)
        requires(!std::is_const_v<Pixel>)
    {
        return ImageView<const Pixel>::unchecked(data_, width_, height_, strideBytes_);
    }

    // No checks: for callers that derived the geometry from a view that was checked already.
    static constexpr ImageView unchecked(Pixel* data, int width, int height,
                                         std::size_t strideBytes) noexcept {
        return ImageView(data, width, height, strideBytes);
    }

private:
    constexpr ImageView(Pixel* data, int width, int height, std::size_t strideBytes) noexcept
        : data_(data), width_(width), height_(height), strideBytes_(strideBytes) {}

    Pixel* data_ = nullptr;
    int width_ = 0;
    int height_ = 0;
    std::size_t strideBytes_ = 0;
};

using ColourView = ImageView<Rgb8>;                 // 8-bit RGB, colour camera resolution
using ConstColourView = ImageView<const Rgb8>;
using DepthView = ImageView<std::uint16_t>;          // depth in depth units (normally mm), 0 = none
using ConstDepthView = ImageView<const std::uint16_t>;
using LabelView = ImageView<std::uint8_t>;           // class per pixel, see labels.hpp
using ConstLabelView = ImageView<const std::uint8_t>;

// "depth frame 512x424 expected, got 640x480" when the view is not the expected size.
template <typename Pixel>
Status checkSize(const ImageView<Pixel>& view, int width, int height, const char* what) noexcept {
    if (view.width() != width || view.height() != height) {
        return PICKLINE_FAIL(ErrorCode::kFormat, "%s %dx%d expected, got %dx%d", what, width,
                             height, view.width(), view.height());
    }
    return {};
}

}  // namespace pickline
