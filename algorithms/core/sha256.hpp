// SHA-256 (FIPS 180-4), for checking that a model file is the one its card names. Incremental,
// no allocation; start-up code (a model of a few MB hashes in milliseconds).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

namespace pickline {

class Sha256 {
public:
    using Digest = std::array<std::uint8_t, 32>;
    // 64 lower-case hex digits and a terminating NUL.
    using Hex = std::array<char, 65>;

    Sha256() noexcept;

    void update(std::span<const std::uint8_t> bytes) noexcept;
    void update(std::string_view bytes) noexcept;
    // Pads and returns the digest; the object is then reset for a new message.
    Digest finish() noexcept;

    static Digest of(std::span<const std::uint8_t> bytes) noexcept;
    static Hex toHex(const Digest& digest) noexcept;

private:
    void block(const std::uint8_t* p) noexcept;
    void reset() noexcept;

    std::array<std::uint32_t, 8> state_{};
    std::array<std::uint8_t, 64> buffer_{};
    std::size_t buffered_ = 0;
    std::uint64_t totalBytes_ = 0;
};

}  // namespace pickline
