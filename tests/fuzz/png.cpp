// Fuzz target: PNG files as the replay camera decodes them (drivers/image_io/png.hpp) — colour,
// labels and depth images — with the reader's arena file buffer and decoder scratch.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "algorithms/core/arena.hpp"
#include "drivers/image_io/png.hpp"
#include "tests/fuzz/fuzz_support.hpp"

namespace {

constexpr int kMaxWidth = 512;
constexpr std::size_t kMaxFileBytes = 256 * 1024;

struct Reader {
    pickline::Arena arena;
    pickline::PngReader png;
};

Reader& reader() {
    static Reader* r = [] {
        const std::size_t scratch = pickline::PngReader::scratchBytesFor(kMaxWidth);
        auto arena = pickline::Arena::create(kMaxFileBytes + scratch + 4096);
        if (!arena) pickline::fuzz::fail("png: no arena");
        auto* out = new Reader{std::move(*arena), {}};
        auto png = pickline::PngReader::create(out->arena, kMaxFileBytes, scratch);
        if (!png) pickline::fuzz::fail("png: no reader");
        out->png = *png;
        return out;
    }();
    return *r;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size > kMaxFileBytes) return 0;
    const std::string path = pickline::fuzz::ScratchDir::get().file("image.png", data, size);
    Reader& r = reader();
    auto info = r.png.inspect(path.c_str());
    // Decode at the size the header gives when it is small, else at a fixed one (a size mismatch).
    int w = 64, h = 64;
    if (info && info->width > 0 && info->height > 0 && info->width <= kMaxWidth &&
        info->height <= kMaxWidth) {
        w = info->width;
        h = info->height;
    }
    const auto pixels = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
    std::vector<pickline::Rgb8> colour(pixels);
    std::vector<std::uint8_t> labels(pixels);
    std::vector<std::uint16_t> depth(pixels);
    (void)r.png.readRgb8(path.c_str(), pickline::ColourView::packed(colour.data(), w, h));
    (void)r.png.readGrey8(path.c_str(), pickline::LabelView::packed(labels.data(), w, h));
    (void)r.png.readGrey16(path.c_str(), pickline::Grey16View::packed(depth.data(), w, h));
    return 0;
}
