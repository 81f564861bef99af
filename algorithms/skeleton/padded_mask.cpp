#include "algorithms/skeleton/padded_mask.hpp"

#include <cstring>

namespace pickline::skeleton {

std::size_t paddedCapacity(int maxWidth, int maxHeight) noexcept {
    return static_cast<std::size_t>(maxWidth + 2) * static_cast<std::size_t>(maxHeight + 2);
}

Status checkMaxSize(int maxWidth, int maxHeight, const char* stage) noexcept {
    // Indices are 32-bit; 16384 x 16384 leaves a wide margin.
    constexpr int kLimit = 16384;
    if (maxWidth <= 0 || maxHeight <= 0 || maxWidth > kLimit || maxHeight > kLimit) {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument,
                             "%s: largest image %dx%d must be 1..%d on each side", stage, maxWidth,
                             maxHeight, kLimit);
    }
    return {};
}

Status PaddedMask::configure(int maxWidth, int maxHeight, Arena& arena, const char* name) noexcept {
    PICKLINE_TRY(checkMaxSize(maxWidth, maxHeight, name));
    auto bytes = arena.allocate<std::uint8_t>(paddedCapacity(maxWidth, maxHeight), name);
    if (!bytes) return std::unexpected(bytes.error());
    bytes_ = *bytes;
    maxWidth_ = maxWidth;
    maxHeight_ = maxHeight;
    width_ = 0;
    height_ = 0;
    stride_ = 0;
    return {};
}

Status PaddedMask::load(ConstLabelView mask, const char* what) noexcept {
    if (mask.empty()) {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument, "%s: empty mask", what);
    }
    if (mask.width() > maxWidth_ || mask.height() > maxHeight_) {
        return PICKLINE_FAIL(ErrorCode::kCapacity, "%s: mask %dx%d exceeds the configured %dx%d",
                             what, mask.width(), mask.height(), maxWidth_, maxHeight_);
    }
    width_ = mask.width();
    height_ = mask.height();
    stride_ = width_ + 2;
    std::uint8_t* base = bytes_.data();
    std::memset(base, 0, static_cast<std::size_t>(stride_));
    std::memset(base + static_cast<std::size_t>(stride_) * static_cast<std::size_t>(height_ + 1), 0,
                static_cast<std::size_t>(stride_));
    // Sizes in locals: byte stores may alias the members, which the loops would re-read on every
    // pixel (and not vectorise).
    const int w = width_, h = height_;
    for (int y = 0; y < h; ++y) {
        const std::uint8_t* in = mask.row(y);
        std::uint8_t* out = row(y);
        out[-1] = 0;
        out[w] = 0;
        for (int x = 0; x < w; ++x) out[x] = in[x] != 0 ? 1 : 0;
    }
    return {};
}

Status PaddedMask::store(LabelView out, const char* what) const noexcept {
    PICKLINE_TRY(checkSize(out, width_, height_, what));
    const int w = width_, h = height_;  // locals, as in load()
    for (int y = 0; y < h; ++y) {
        const std::uint8_t* in = bytes_.data() + index(0, y);
        std::uint8_t* dst = out.row(y);
        for (int x = 0; x < w; ++x) dst[x] = in[x] & 1u;
    }
    return {};
}

}  // namespace pickline::skeleton
