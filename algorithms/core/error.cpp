#include "algorithms/core/error.hpp"

#include <cstdarg>
#include <cstdio>
#include <cstring>

namespace pickline {

const char* errorCodeName(ErrorCode code) noexcept {
    switch (code) {
        case ErrorCode::kInvalidArgument: return "invalid argument";
        case ErrorCode::kOutOfRange: return "out of range";
        case ErrorCode::kCapacity: return "capacity";
        case ErrorCode::kIo: return "i/o";
        case ErrorCode::kParse: return "parse";
        case ErrorCode::kFormat: return "format";
        case ErrorCode::kNotFound: return "not found";
        case ErrorCode::kTimeout: return "timeout";
        case ErrorCode::kDevice: return "device";
        case ErrorCode::kInternal: return "internal";
    }
    return "unknown";
}

namespace {

void formatInto(char* out, std::size_t size, const char* format, va_list args) noexcept {
    const int n = std::vsnprintf(out, size, format, args);
    if (n < 0) {
        std::snprintf(out, size, "(unformattable message: %s)", format);
    } else if (static_cast<std::size_t>(n) >= size && size > 4) {
        std::memcpy(out + size - 4, "...", 4);
    }
}

}  // namespace

Error Error::make(ErrorCode code, const char* format, ...) noexcept {
    Error e;
    e.code_ = code;
    va_list args;
    va_start(args, format);
    formatInto(e.message_, kMaxMessage, format, args);
    va_end(args);
    return e;
}

Error Error::fromErrno(ErrorCode code, int savedErrno, const char* format, ...) noexcept {
    Error e;
    e.code_ = code;
    e.errno_ = savedErrno;
    va_list args;
    va_start(args, format);
    char head[kMaxMessage];
    formatInto(head, sizeof head, format, args);
    va_end(args);
    char reason[128];
    // XSI strerror_r would need feature macros; strerrordesc_np is glibc's allocation-free table.
    const char* text = strerrordesc_np(savedErrno);
    std::snprintf(reason, sizeof reason, "%s", text != nullptr ? text : "unknown error");
    const int n = std::snprintf(e.message_, kMaxMessage, "%s: %s (errno %d)", head, reason, savedErrno);
    if (n >= static_cast<int>(kMaxMessage)) {
        std::memcpy(e.message_ + kMaxMessage - 4, "...", 4);
    }
    return e;
}

Error& Error::prefix(const char* format, ...) noexcept {
    char head[kMaxMessage];
    va_list args;
    va_start(args, format);
    formatInto(head, sizeof head, format, args);
    va_end(args);
    char old[kMaxMessage];
    std::memcpy(old, message_, kMaxMessage);
    const int n = std::snprintf(message_, kMaxMessage, "%s%s", head, old);
    if (n >= static_cast<int>(kMaxMessage)) {
        std::memcpy(message_ + kMaxMessage - 4, "...", 4);
    }
    return *this;
}

}  // namespace pickline
