// Helpers shared by the fuzz targets (tests/fuzz/*.cpp): reading the input as fields, and a file
// for the readers that take a path. Fuzz code only; may allocate.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

namespace pickline::fuzz {

// Consumes the input from the front; past the end every read gives 0.
class Bytes {
public:
    Bytes(const std::uint8_t* data, std::size_t size) noexcept : data_(data), size_(size) {}

    std::uint8_t u8() noexcept { return pos_ < size_ ? data_[pos_++] : std::uint8_t{0}; }
    std::uint16_t u16() noexcept {
        const auto lo = u8();
        return static_cast<std::uint16_t>(lo | (u8() << 8));
    }
    std::size_t remaining() const noexcept { return size_ - pos_; }
    const std::uint8_t* here() const noexcept { return data_ + pos_; }
    void skip(std::size_t n) noexcept { pos_ += n < remaining() ? n : remaining(); }

private:
    const std::uint8_t* data_;
    std::size_t size_;
    std::size_t pos_ = 0;
};

// A folder of this process's own under $TMPDIR (or /tmp), removed at exit (by the destructor of
// the one instance); `file` writes `name` in it and returns its path.
class ScratchDir {
public:
    static ScratchDir& get();
    ~ScratchDir();
    ScratchDir(const ScratchDir&) = delete;
    ScratchDir& operator=(const ScratchDir&) = delete;
    const std::string& path() const noexcept { return path_; }
    std::string file(const char* name, const std::uint8_t* data, std::size_t size) const;

private:
    ScratchDir();
    std::string path_;
};

// Stops the fuzzer with a message when an invariant of the code under test is broken.
[[noreturn]] void fail(const char* what);
#define PICKLINE_FUZZ_CHECK(cond)                                            \
    do {                                                                     \
        if (!(cond)) ::pickline::fuzz::fail(__FILE__ ": check failed: " #cond); \
    } while (false)

}  // namespace pickline::fuzz
