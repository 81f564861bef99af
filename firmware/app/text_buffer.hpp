// Formats text into a fixed buffer the caller owns: the per-frame console and targets lines are
// built here without touching the heap. Running out of room is remembered, never written past.
#pragma once

#include <cstdarg>
#include <cstddef>

namespace pickline {

class TextBuffer {
public:
    TextBuffer(char* out, std::size_t capacity) noexcept;

    // printf-style; on overflow the buffer keeps what fitted before this call.
    void append(const char* format, ...) noexcept __attribute__((format(printf, 2, 3)));
    // `text` as a JSON string literal: quotes, backslash, control characters escaped.
    void appendJsonString(const char* text) noexcept;
    // A float with `decimals` places, or null when it is not finite (JSON has no NaN).
    void appendJsonNumber(double value, int decimals) noexcept;

    void clear() noexcept;
    const char* data() const noexcept { return out_; }
    std::size_t size() const noexcept { return used_; }
    bool overflow() const noexcept { return overflow_; }

private:
    void put(char c) noexcept;

    char* out_;
    std::size_t capacity_;
    std::size_t used_ = 0;
    bool overflow_ = false;
};

// vprintf-style into `text` (`size` bytes), cut to fit: for console lines, where a long error
// message is better cut than dropped. Returns the length written, 0 when there is nothing.
std::size_t formatTruncated(char* text, std::size_t size, const char* format, std::va_list args) noexcept;

}  // namespace pickline
