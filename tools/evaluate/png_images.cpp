#include "tools/evaluate/png_images.hpp"

#include <filesystem>
#include <system_error>

#include "algorithms/core/arena.hpp"
#include "drivers/image_io/png.hpp"

namespace pickline {
namespace {

// Arena, reader and header for one file.
struct OpenPng {
    Arena arena;
    PngReader reader;
    PngInfo info;
};

Expected<OpenPng> openPng(const std::string& path) {
    std::error_code ec;
    const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
    if (ec) {
        return PICKLINE_FAIL(ErrorCode::kNotFound, "%s: cannot open the file", path.c_str());
    }
    // Decoder scratch sized for the widest image a PNG header can name is far too big; the
    // header is read first with a small scratch, then the reader is rebuilt for that width.
    const std::size_t fileBytes = static_cast<std::size_t>(bytes) + 1;
    const std::size_t probeScratch = PngReader::scratchBytesFor(1);
    auto probeArena = Arena::create(fileBytes + probeScratch + 4 * Arena::kDefaultAlignment);
    if (!probeArena) return std::unexpected(probeArena.error());
    auto probe = PngReader::create(*probeArena, fileBytes, probeScratch);
    if (!probe) return std::unexpected(probe.error());
    auto info = probe->inspect(path.c_str());
    if (!info) return std::unexpected(info.error());
    const std::size_t scratch = PngReader::scratchBytesFor(info->width);
    auto arena = Arena::create(fileBytes + scratch + 4 * Arena::kDefaultAlignment);
    if (!arena) return std::unexpected(arena.error());
    auto reader = PngReader::create(*arena, fileBytes, scratch);
    if (!reader) return std::unexpected(reader.error());
    return OpenPng{std::move(*arena), std::move(*reader), *info};
}

}  // namespace

Expected<OwnedLabelImage> readLabelPng(const std::string& path) {
    auto png = openPng(path);
    if (!png) return std::unexpected(png.error());
    OwnedLabelImage image;
    image.width = png->info.width;
    image.height = png->info.height;
    image.pixels.resize(static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height));
    PICKLINE_TRY(png->reader.readGrey8(
        path.c_str(), LabelView::packed(image.pixels.data(), image.width, image.height)));
    return image;
}

Expected<OwnedColourImage> readColourPng(const std::string& path) {
    auto png = openPng(path);
    if (!png) return std::unexpected(png.error());
    OwnedColourImage image;
    image.width = png->info.width;
    image.height = png->info.height;
    image.pixels.resize(static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height));
    PICKLINE_TRY(png->reader.readRgb8(
        path.c_str(), ColourView::packed(image.pixels.data(), image.width, image.height)));
    return image;
}

}  // namespace pickline
