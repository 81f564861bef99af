#include "drivers/image_io/png.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <vector>

#include <spng.h>

namespace pickline {

namespace {

// libspng's allocator hooks carry no context pointer, so the scratch region in use is per thread.
struct BumpScratch {
    std::byte* base = nullptr;
    std::size_t capacity = 0;
    std::size_t used = 0;
    bool exhausted = false;
};
thread_local BumpScratch* tCurrentScratch = nullptr;

constexpr std::size_t kHeader = 16;  // block size stored in front of each block, keeps 16-alignment

void* bumpMalloc(std::size_t size) {
    BumpScratch* s = tCurrentScratch;
    if (s == nullptr) return nullptr;
    const std::size_t need = kHeader + ((size + 15) & ~std::size_t{15});
    if (need < size || s->capacity - s->used < need) {
        s->exhausted = true;
        return nullptr;
    }
    std::byte* block = s->base + s->used;
    s->used += need;
    std::memcpy(block, &size, sizeof size);
    return block + kHeader;
}
void* bumpCalloc(std::size_t n, std::size_t size) {
    if (size != 0 && n > SIZE_MAX / size) return nullptr;
    void* p = bumpMalloc(n * size);
    if (p != nullptr) std::memset(p, 0, n * size);
    return p;
}
void* bumpRealloc(void* old, std::size_t size) {
    if (old == nullptr) return bumpMalloc(size);
    std::size_t oldSize = 0;
    std::memcpy(&oldSize, static_cast<std::byte*>(old) - kHeader, sizeof oldSize);
    if (size <= oldSize) return old;
    void* p = bumpMalloc(size);
    if (p != nullptr) std::memcpy(p, old, oldSize);
    return p;
}
void bumpFree(void*) {}

struct SpngCtxDeleter {
    void operator()(spng_ctx* c) const noexcept { spng_ctx_free(c); }
};
using SpngCtx = std::unique_ptr<spng_ctx, SpngCtxDeleter>;

const char* colourTypeName(int t) noexcept {
    switch (t) {
        case SPNG_COLOR_TYPE_GRAYSCALE: return "grey";
        case SPNG_COLOR_TYPE_TRUECOLOR: return "RGB";
        case SPNG_COLOR_TYPE_INDEXED: return "palette";
        case SPNG_COLOR_TYPE_GRAYSCALE_ALPHA: return "grey+alpha";
        case SPNG_COLOR_TYPE_TRUECOLOR_ALPHA: return "RGBA";
        default: return "unknown";
    }
}

}  // namespace

std::size_t PngReader::scratchBytesFor(int maxWidth) noexcept {
    // Context and zlib state (~64 KiB with the 32 KiB window) plus a few scanlines of the widest
    // pixel format libspng keeps (RGBA16: 8 bytes a pixel).
    const std::size_t w = maxWidth > 0 ? static_cast<std::size_t>(maxWidth) : 1;
    return 256 * 1024 + 8 * w * 8;
}

Expected<PngReader> PngReader::create(Arena& arena, std::size_t maxFileBytes,
                                      std::size_t scratchBytes) noexcept {
    auto file = arena.allocate<std::byte>(maxFileBytes, "png.file_buffer");
    if (!file) return std::unexpected(file.error());
    auto scratch = arena.allocate<std::byte>(scratchBytes, "png.decoder_scratch");
    if (!scratch) return std::unexpected(scratch.error());
    PngReader r;
    r.file_ = *file;
    r.scratch_ = *scratch;
    return r;
}

Status PngReader::load(const char* path) noexcept {
    fileBytes_ = 0;
    const int fd = ::open(path, O_RDONLY | O_CLOEXEC);
    if (fd < 0) {
        return std::unexpected(Error::fromErrno(
            errno == ENOENT ? ErrorCode::kNotFound : ErrorCode::kIo, errno, "%s", path));
    }
    struct stat st {};
    if (::fstat(fd, &st) != 0) {
        const int e = errno;
        ::close(fd);
        return std::unexpected(Error::fromErrno(ErrorCode::kIo, e, "%s", path));
    }
    const auto size = static_cast<std::size_t>(st.st_size);
    if (size > file_.size()) {
        ::close(fd);
        return PICKLINE_FAIL(ErrorCode::kCapacity,
                             "%s: file of %zu bytes exceeds the PNG buffer of %zu bytes", path,
                             size, file_.size());
    }
    std::size_t got = 0;
    while (got < size) {
        const ssize_t n = ::read(fd, file_.data() + got, size - got);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) {
            const int e = errno;
            ::close(fd);
            return std::unexpected(Error::fromErrno(ErrorCode::kIo, e, "%s", path));
        }
        if (n == 0) break;
        got += static_cast<std::size_t>(n);
    }
    ::close(fd);
    fileBytes_ = got;
    return {};
}

Expected<PngInfo> PngReader::inspect(const char* path) noexcept {
    if (file_.empty()) {
        return PICKLINE_FAIL(ErrorCode::kInternal, "%s: PNG reader used before create()", path);
    }
    PICKLINE_TRY(load(path));
    BumpScratch scratch{scratch_.data(), scratch_.size(), 0, false};
    tCurrentScratch = &scratch;
    spng_alloc alloc{bumpMalloc, bumpRealloc, bumpCalloc, bumpFree};
    SpngCtx ctx(spng_ctx_new2(&alloc, 0));
    PngInfo info;
    Status status;
    spng_ihdr ihdr{};
    int rc = SPNG_EMEM;
    if (ctx && (rc = spng_set_png_buffer(ctx.get(), file_.data(), fileBytes_)) == 0) {
        rc = spng_get_ihdr(ctx.get(), &ihdr);
    }
    if (rc != 0) {
        status = PICKLINE_FAIL(ErrorCode::kParse, "%s: not a readable PNG (%s)", path,
                               spng_strerror(rc));
    } else {
        info = {static_cast<int>(ihdr.width), static_cast<int>(ihdr.height), ihdr.bit_depth,
                ihdr.color_type};
    }
    ctx.reset();
    tCurrentScratch = nullptr;
    if (!status) return std::unexpected(status.error());
    return info;
}

Status PngReader::decode(const char* path, void* out, std::size_t outBytes, int width, int height,
                         int wantBitDepth, int wantColour, int format) noexcept {
    if (file_.empty()) {
        return PICKLINE_FAIL(ErrorCode::kInternal, "%s: PNG reader used before create()", path);
    }
    PICKLINE_TRY(load(path));
    BumpScratch scratch{scratch_.data(), scratch_.size(), 0, false};
    tCurrentScratch = &scratch;
    spng_alloc alloc{bumpMalloc, bumpRealloc, bumpCalloc, bumpFree};
    SpngCtx ctx(spng_ctx_new2(&alloc, 0));
    Status status;
    auto fail = [&](ErrorCode code, const char* what, int rc) {
        if (scratch.exhausted) {
            status = PICKLINE_FAIL(ErrorCode::kCapacity,
                                   "%s: PNG decoder scratch of %zu bytes is too small", path,
                                   scratch.capacity);
        } else {
            status = PICKLINE_FAIL(code, "%s: %s (%s)", path, what, spng_strerror(rc));
        }
    };
    spng_ihdr ihdr{};
    int rc = 0;
    if (!ctx) {
        fail(ErrorCode::kCapacity, "cannot start the decoder", SPNG_EMEM);
    } else if ((rc = spng_set_png_buffer(ctx.get(), file_.data(), fileBytes_)) != 0 ||
               (rc = spng_set_image_limits(ctx.get(), 16384, 16384)) != 0 ||
               (rc = spng_set_chunk_limits(ctx.get(), 1u << 20, 1u << 20)) != 0 ||
               (rc = spng_get_ihdr(ctx.get(), &ihdr)) != 0) {
        fail(ErrorCode::kParse, "not a readable PNG", rc);
    } else if (static_cast<int>(ihdr.width) != width || static_cast<int>(ihdr.height) != height) {
        status = PICKLINE_FAIL(ErrorCode::kFormat, "%s: %dx%d expected, got %ux%u", path, width,
                               height, ihdr.width, ihdr.height);
    } else if ((wantBitDepth != 0 && ihdr.bit_depth != wantBitDepth) ||
               (wantColour >= 0 && ihdr.color_type != wantColour)) {
        status = PICKLINE_FAIL(ErrorCode::kFormat, "%s: %d-bit %s expected, got %d-bit %s", path,
                               wantBitDepth, colourTypeName(wantColour), ihdr.bit_depth,
                               colourTypeName(ihdr.color_type));
    } else {
        std::size_t need = 0;
        if ((rc = spng_decoded_image_size(ctx.get(), format, &need)) != 0) {
            fail(ErrorCode::kFormat, "cannot decode to the requested format", rc);
        } else if (need != outBytes) {
            status = PICKLINE_FAIL(ErrorCode::kFormat, "%s: decodes to %zu bytes, buffer has %zu",
                                   path, need, outBytes);
        } else if ((rc = spng_decode_image(ctx.get(), out, outBytes, format, 0)) != 0) {
            fail(ErrorCode::kParse, "corrupt or truncated image data", rc);
        } else if (!endsWithIend()) {
            status = PICKLINE_FAIL(ErrorCode::kParse, "%s: truncated (the file does not end in IEND)",
                                   path);
        }
    }
    ctx.reset();
    tCurrentScratch = nullptr;
    return status;
}

bool PngReader::endsWithIend() const noexcept {
    static constexpr unsigned char kIend[12] = {0, 0, 0, 0, 'I', 'E', 'N', 'D', 0xAE, 0x42, 0x60, 0x82};
    return fileBytes_ >= sizeof kIend &&
           std::memcmp(file_.data() + fileBytes_ - sizeof kIend, kIend, sizeof kIend) == 0;
}

Status PngReader::readRgb8(const char* path, ColourView out) noexcept {
    if (!out.isPacked() || out.empty()) {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument, "%s: destination must be packed", path);
    }
    return decode(path, out.data(), out.pixelCount() * sizeof(Rgb8), out.width(), out.height(), 8,
                  -1, SPNG_FMT_RGB8);
}

Status PngReader::readGrey8(const char* path, LabelView out) noexcept {
    if (!out.isPacked() || out.empty()) {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument, "%s: destination must be packed", path);
    }
    return decode(path, out.data(), out.pixelCount(), out.width(), out.height(), 8,
                  SPNG_COLOR_TYPE_GRAYSCALE, SPNG_FMT_PNG);
}

Status PngReader::readGrey16(const char* path, Grey16View out) noexcept {
    if (!out.isPacked() || out.empty()) {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument, "%s: destination must be packed", path);
    }
    // SPNG_FMT_PNG gives 16-bit samples in host byte order.
    return decode(path, out.data(), out.pixelCount() * sizeof(std::uint16_t), out.width(),
                  out.height(), 16, SPNG_COLOR_TYPE_GRAYSCALE, SPNG_FMT_PNG);
}

namespace {

Status encode(const char* path, const void* pixels, int width, int height, std::size_t rowBytes,
              std::size_t strideBytes, int bitDepth, int colourType) {
    SpngCtx ctx(spng_ctx_new(SPNG_CTX_ENCODER));
    if (!ctx) return PICKLINE_FAIL(ErrorCode::kCapacity, "%s: cannot start the PNG encoder", path);
    // Tightly packed copy: libspng encodes whole images from contiguous memory.
    std::vector<unsigned char> packed(rowBytes * static_cast<std::size_t>(height));
    for (int y = 0; y < height; ++y) {
        std::memcpy(packed.data() + rowBytes * static_cast<std::size_t>(y),
                    static_cast<const unsigned char*>(pixels) + strideBytes * static_cast<std::size_t>(y),
                    rowBytes);
    }
    // 16-bit samples are in host order; with SPNG_FMT_PNG libspng writes them big-endian.
    spng_ihdr ihdr{};
    ihdr.width = static_cast<std::uint32_t>(width);
    ihdr.height = static_cast<std::uint32_t>(height);
    ihdr.bit_depth = static_cast<std::uint8_t>(bitDepth);
    ihdr.color_type = static_cast<std::uint8_t>(colourType);
    int rc = spng_set_ihdr(ctx.get(), &ihdr);
    if (rc == 0) rc = spng_set_option(ctx.get(), SPNG_ENCODE_TO_BUFFER, 1);
    if (rc == 0) rc = spng_set_option(ctx.get(), SPNG_IMG_COMPRESSION_LEVEL, 6);
    if (rc == 0) {
        rc = spng_encode_image(ctx.get(), packed.data(), packed.size(), SPNG_FMT_PNG,
                               SPNG_ENCODE_FINALIZE);
    }
    if (rc != 0) {
        return PICKLINE_FAIL(ErrorCode::kFormat, "%s: PNG encoding failed (%s)", path, spng_strerror(rc));
    }
    std::size_t len = 0;
    int err = 0;
    std::unique_ptr<void, decltype(&std::free)> buffer(spng_get_png_buffer(ctx.get(), &len, &err),
                                                       &std::free);
    if (!buffer || err != 0) {
        return PICKLINE_FAIL(ErrorCode::kFormat, "%s: PNG encoding failed (%s)", path, spng_strerror(err));
    }
    std::FILE* f = std::fopen(path, "wb");
    if (f == nullptr) return std::unexpected(Error::fromErrno(ErrorCode::kIo, errno, "%s", path));
    const std::size_t wrote = std::fwrite(buffer.get(), 1, len, f);
    const int closeRc = std::fclose(f);
    if (wrote != len || closeRc != 0) {
        return std::unexpected(Error::fromErrno(ErrorCode::kIo, errno, "%s: short write", path));
    }
    return {};
}

}  // namespace

Status writePngRgb8(const char* path, ConstColourView image) {
    return encode(path, image.data(), image.width(), image.height(),
                  static_cast<std::size_t>(image.width()) * 3, image.strideBytes(), 8,
                  SPNG_COLOR_TYPE_TRUECOLOR);
}

Status writePngGrey8(const char* path, ConstLabelView image) {
    return encode(path, image.data(), image.width(), image.height(),
                  static_cast<std::size_t>(image.width()), image.strideBytes(), 8,
                  SPNG_COLOR_TYPE_GRAYSCALE);
}

Status writePngGrey16(const char* path, ConstGrey16View image) {
    return encode(path, image.data(), image.width(), image.height(),
                  static_cast<std::size_t>(image.width()) * 2, image.strideBytes(), 16,
                  SPNG_COLOR_TYPE_GRAYSCALE);
}

}  // namespace pickline
