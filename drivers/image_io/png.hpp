// PNG in and out through libspng, so that it cross-builds for arm64 without OpenCV imgcodecs.
//
// PngReader decodes into caller-owned views without touching the heap: the file is read into a
// buffer carved from the arena at start-up, and libspng and zlib allocate from a bump scratch
// region of the arena that is rewound before each decode. The writer is for tools: it may allocate.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "algorithms/core/arena.hpp"
#include "algorithms/core/error.hpp"
#include "algorithms/core/image_view.hpp"

namespace pickline {

using Grey16View = ImageView<std::uint16_t>;
using ConstGrey16View = ImageView<const std::uint16_t>;

struct PngInfo {
    int width = 0;
    int height = 0;
    int bitDepth = 0;   // 1, 2, 4, 8 or 16
    int colourType = 0; // PNG colour type: 0 grey, 2 RGB, 3 palette, 4 grey+alpha, 6 RGBA
};

class PngReader {
public:
    // Scratch that decodes images up to `maxWidth` pixels wide.
    static std::size_t scratchBytesFor(int maxWidth) noexcept;

    // Carves a file buffer of `maxFileBytes` and decoder scratch of `scratchBytes` from the arena.
    static Expected<PngReader> create(Arena& arena, std::size_t maxFileBytes,
                                      std::size_t scratchBytes) noexcept;

    PngReader() noexcept = default;

    // Reads `path` and its header. The pixels are decoded by the read* calls below.
    Expected<PngInfo> inspect(const char* path) noexcept;

    // Each fails, naming the file, when the file is missing, truncated or corrupt, when its size
    // differs from the view's, or when its pixel format is not the one asked for. Colour accepts
    // any 8-bit PNG (grey, palette and alpha are converted); grey8 needs 8-bit grey; grey16 needs
    // 16-bit grey. The view must be packed (stride = width).
    Status readRgb8(const char* path, ColourView out) noexcept;
    Status readGrey8(const char* path, LabelView out) noexcept;
    Status readGrey16(const char* path, Grey16View out) noexcept;

private:
    Status load(const char* path) noexcept;
    bool endsWithIend() const noexcept;
    Status decode(const char* path, void* out, std::size_t outBytes, int width, int height,
                  int wantBitDepth, int wantColour, int format) noexcept;

    std::span<std::byte> file_;
    std::size_t fileBytes_ = 0;
    std::span<std::byte> scratch_;
};

// Writers for tools (scene generator, overlays). Deterministic output: fixed compression level,
// no timestamps.
Status writePngRgb8(const char* path, ConstColourView image);
Status writePngGrey8(const char* path, ConstLabelView image);
Status writePngGrey16(const char* path, ConstGrey16View image);

}  // namespace pickline
