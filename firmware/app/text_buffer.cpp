#include "firmware/app/text_buffer.hpp"

#include <cmath>
#include <cstdarg>
#include <cstdio>

namespace pickline {

TextBuffer::TextBuffer(char* out, std::size_t capacity) noexcept : out_(out), capacity_(capacity) {
    clear();
}

void TextBuffer::clear() noexcept {
    used_ = 0;
    overflow_ = capacity_ == 0;
    if (capacity_ > 0) out_[0] = '\0';
}

void TextBuffer::append(const char* format, ...) noexcept {
    if (overflow_) return;
    va_list args;
    va_start(args, format);
    const int n = std::vsnprintf(out_ + used_, capacity_ - used_, format, args);
    va_end(args);
    if (n < 0 || static_cast<std::size_t>(n) >= capacity_ - used_) {
        overflow_ = true;
        out_[used_] = '\0';
        return;
    }
    used_ += static_cast<std::size_t>(n);
}

void TextBuffer::put(char c) noexcept {
    if (overflow_) return;
    if (used_ + 1 >= capacity_) {
        overflow_ = true;
        return;
    }
    out_[used_++] = c;
    out_[used_] = '\0';
}

void TextBuffer::appendJsonString(const char* text) noexcept {
    put('"');
    for (const char* p = text; *p != '\0' && !overflow_; ++p) {
        const auto c = static_cast<unsigned char>(*p);
        if (c == '"' || c == '\\') {
            put('\\');
            put(static_cast<char>(c));
        } else if (c == '\n') {
            append("\\n");
        } else if (c == '\t') {
            append("\\t");
        } else if (c < 0x20) {
            append("\\u%04x", c);
        } else {
            put(static_cast<char>(c));
        }
    }
    put('"');
}

void TextBuffer::appendJsonNumber(double value, int decimals) noexcept {
    if (!std::isfinite(value)) {
        append("null");
        return;
    }
    // Printing -0.0 as "-0.000" would differ from a value that rounds from either side.
    if (value == 0.0) value = 0.0;
    append("%.*f", decimals, value);
}

std::size_t formatTruncated(char* text, std::size_t size, const char* format, std::va_list args) noexcept {
    if (size == 0) return 0;
    const int n = std::vsnprintf(text, size, format, args);
    if (n <= 0) return 0;
    return static_cast<std::size_t>(n) < size ? static_cast<std::size_t>(n) : size - 1;
}

}  // namespace pickline
