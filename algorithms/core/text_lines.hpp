// Reading the small line-oriented text files of trained parameters (GMM models, SVM models):
// lines with their numbers for messages, blank lines and '#' comments skipped, whitespace-separated
// words, and finite numbers that must fill the whole word. Start-up code; no allocation.
#pragma once

#include <charconv>
#include <cmath>
#include <cstddef>
#include <string_view>
#include <system_error>

namespace pickline {

struct TextLines {
    std::string_view text;
    std::size_t pos = 0;
    int number = 0;  // of the line last returned, from 1

    // The next line that is not blank or a comment, trimmed; false at the end.
    bool next(std::string_view& line) noexcept {
        while (pos < text.size()) {
            const std::size_t end = text.find('\n', pos);
            const std::size_t stop = end == std::string_view::npos ? text.size() : end;
            std::string_view l = text.substr(pos, stop - pos);
            pos = stop + 1;
            ++number;
            while (!l.empty() && (l.back() == '\r' || l.back() == ' ' || l.back() == '\t')) l.remove_suffix(1);
            while (!l.empty() && (l.front() == ' ' || l.front() == '\t')) l.remove_prefix(1);
            if (l.empty() || l.front() == '#') continue;
            line = l;
            return true;
        }
        return false;
    }
};

// Splits off the next whitespace-separated word of `line` (empty at its end).
inline std::string_view nextWord(std::string_view& line) noexcept {
    while (!line.empty() && (line.front() == ' ' || line.front() == '\t')) line.remove_prefix(1);
    std::size_t n = 0;
    while (n < line.size() && line[n] != ' ' && line[n] != '\t') ++n;
    const std::string_view w = line.substr(0, n);
    line.remove_prefix(n);
    return w;
}

// The whole word as a finite number.
inline bool parseNumber(std::string_view w, double& v) noexcept {
    if (w.empty()) return false;
    const auto r = std::from_chars(w.data(), w.data() + w.size(), v);
    return r.ec == std::errc{} && r.ptr == w.data() + w.size() && std::isfinite(v);
}

}  // namespace pickline
