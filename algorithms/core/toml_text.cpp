#include "algorithms/core/toml_text.hpp"

namespace pickline {

namespace {

// Length of the UTF-8 sequence that starts at text[i] (lead byte and continuation bytes only; no
// check for overlong forms), or 0 if none does.
std::size_t utf8Sequence(std::string_view text, std::size_t i) noexcept {
    const auto lead = static_cast<unsigned char>(text[i]);
    const std::size_t n = lead >= 0xC2 && lead <= 0xDF ? 2 : lead >= 0xE0 && lead <= 0xEF ? 3
                        : lead >= 0xF0 && lead <= 0xF4 ? 4 : 0;
    if (n == 0 || i + n > text.size()) return 0;
    for (std::size_t k = 1; k < n; ++k) {
        if ((static_cast<unsigned char>(text[i + k]) & 0xC0) != 0x80) return 0;
    }
    return n;
}

}  // namespace

std::size_t binaryByteOffset(std::string_view text, std::uint32_t& line) noexcept {
    line = 1;
    for (std::size_t i = 0; i < text.size(); ++i) {
        const auto u = static_cast<unsigned char>(text[i]);
        if (u == '\n') {
            ++line;
        }
        const bool control = u < 0x20 && u != '\t' && u != '\n' && u != '\r';
        if (control || u == 0x7f) {
            return i + 1;
        }
    }
    return 0;
}

std::size_t nonAsciiOffset(std::string_view text, std::uint32_t& line) noexcept {
    enum class In { kCode, kComment, kBasic, kLiteral, kMultiBasic, kMultiLiteral };
    In in = In::kCode;
    line = 1;
    const auto triple = [&](std::size_t i, char q) {
        return i + 2 < text.size() && text[i] == q && text[i + 1] == q && text[i + 2] == q;
    };
    const std::size_t start = text.starts_with("\xEF\xBB\xBF") ? 3 : 0;  // a byte order mark
    for (std::size_t i = start; i < text.size(); ++i) {
        const char c = text[i];
        if (c == '\n') {
            ++line;
            if (in == In::kComment || in == In::kBasic || in == In::kLiteral) in = In::kCode;
            continue;
        }
        if (static_cast<unsigned char>(c) > 0x7F) {
            // Bytes that are not UTF-8 are left to toml++'s reader, which refuses them before
            // it classifies anything ("not UTF-8 text").
            if (in != In::kComment && utf8Sequence(text, i) != 0) return i + 1;
            continue;
        }
        switch (in) {
            case In::kCode:
                if (c == '#') {
                    in = In::kComment;
                } else if (triple(i, '"')) {
                    in = In::kMultiBasic;
                    i += 2;
                } else if (triple(i, '\'')) {
                    in = In::kMultiLiteral;
                    i += 2;
                } else if (c == '"') {
                    in = In::kBasic;
                } else if (c == '\'') {
                    in = In::kLiteral;
                }
                break;
            case In::kComment: break;
            case In::kBasic:
            case In::kMultiBasic:
                if (c == '\\') {
                    const bool next = i + 1 < text.size() && text[i + 1] != '\n' &&
                                      static_cast<unsigned char>(text[i + 1]) <= 0x7F;
                    if (next) ++i;  // the escaped character
                } else if (in == In::kBasic ? c == '"' : triple(i, '"')) {
                    if (in == In::kMultiBasic) i += 2;
                    in = In::kCode;
                }
                break;
            case In::kLiteral:
            case In::kMultiLiteral:
                if (in == In::kLiteral ? c == '\'' : triple(i, '\'')) {
                    if (in == In::kMultiLiteral) i += 2;
                    in = In::kCode;
                }
                break;
        }
    }
    return 0;
}

}  // namespace pickline
