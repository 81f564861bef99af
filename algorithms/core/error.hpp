// Errors as values: a code, the errno where the OS gave one, and a message a person can act on.
// Error lives in a fixed buffer so that reporting a failure never allocates.
#pragma once

#include <cstddef>
#include <cstdint>
#include <expected>

namespace pickline {

enum class ErrorCode : std::uint8_t {
    kInvalidArgument,  // caller passed something that can never work
    kOutOfRange,       // a value outside its allowed range
    kCapacity,         // a fixed buffer is too small for the request
    kIo,               // the OS refused a read, write or open (errno kept)
    kParse,            // malformed text or binary input
    kFormat,           // well-formed input of the wrong shape (size, type, version)
    kNotFound,         // a file, key or device is absent
    kTimeout,          // nothing arrived in time
    kDevice,           // hardware misbehaved or vanished
    kInternal,         // a broken invariant: a bug in pickline
};

const char* errorCodeName(ErrorCode code) noexcept;

class Error {
public:
    static constexpr std::size_t kMaxMessage = 256;

    // printf-style message; truncated (with "...") beyond kMaxMessage - 1 characters.
    static Error make(ErrorCode code, const char* format, ...) noexcept
        __attribute__((format(printf, 2, 3)));
    // As make(), keeping the errno the OS reported; the message gets ": strerror(errno)" appended.
    static Error fromErrno(ErrorCode code, int savedErrno, const char* format, ...) noexcept
        __attribute__((format(printf, 3, 4)));

    ErrorCode code() const noexcept { return code_; }
    int savedErrno() const noexcept { return errno_; }
    const char* message() const noexcept { return message_; }

    // Prefixes context ("config.toml: ") to the message, keeping code and errno.
    Error& prefix(const char* format, ...) noexcept __attribute__((format(printf, 2, 3)));

private:
    Error() noexcept = default;
    ErrorCode code_ = ErrorCode::kInternal;
    int errno_ = 0;
    char message_[kMaxMessage] = {};
};

template <typename T>
using Expected = std::expected<T, Error>;
using Status = std::expected<void, Error>;

// Shorthand for `return std::unexpected(Error::make(...))`.
#define PICKLINE_FAIL(code, ...) ::std::unexpected(::pickline::Error::make((code), __VA_ARGS__))

// Propagates a failed Status/Expected from the current function.
#define PICKLINE_TRY(expr)                                     \
    do {                                                       \
        auto pickline_try_result_ = (expr);                    \
        if (!pickline_try_result_) {                           \
            return ::std::unexpected(pickline_try_result_.error()); \
        }                                                      \
    } while (false)

}  // namespace pickline
