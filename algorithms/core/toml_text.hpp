// Checks on the bytes of a TOML file before toml++ sees them, shared by the readers of the
// configuration (firmware/config) and of model cards (algorithms/segmentation/dnn).
//
// Debian's toml++ 3.3.0 reaches __builtin_unreachable() (undefined behaviour) when it classifies
// some non-ASCII code points as whitespace or key characters (its issues 190 and 295: found by
// tests/fuzz/config with "[\xef\xb3\xbf"). pickline's TOML files are therefore ASCII outside
// comments; comments may hold UTF-8. Start-up code; no allocation.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace pickline {

// Offset + 1 of the first byte that cannot be in a text file (NUL, or a control character other
// than tab, CR, LF, or DEL), or 0 when there is none; `line` is its line (from 1).
std::size_t binaryByteOffset(std::string_view text, std::uint32_t& line) noexcept;

// Offset + 1 of the first byte above 0x7F that starts a UTF-8 sequence outside a comment (0 if
// none), and its line. Strings are followed (basic with escapes, literal, and both multi-line
// forms) so that a '#' inside one is no comment. Bytes that are not UTF-8 are left to toml++'s
// reader, which refuses them before it classifies anything ("not UTF-8 text").
std::size_t nonAsciiOffset(std::string_view text, std::uint32_t& line) noexcept;

}  // namespace pickline
