// Owning images for tests and benchmarks, masks written as text, and neighbour counts.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "algorithms/core/image_view.hpp"

namespace pickline::test {

struct TestImage {
    int width = 0;
    int height = 0;
    std::vector<std::uint8_t> pixels;

    TestImage() = default;
    TestImage(int w, int h, std::uint8_t value = 0)
        : width(w), height(h), pixels(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), value) {}

    LabelView view() { return LabelView::packed(pixels.data(), width, height); }
    ConstLabelView view() const { return ConstLabelView::packed(pixels.data(), width, height); }
    std::uint8_t& at(int x, int y) {
        return pixels[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)];
    }
    std::uint8_t at(int x, int y) const {
        return pixels[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)];
    }
    // 0 outside the image.
    std::uint8_t get(int x, int y) const {
        return (x < 0 || y < 0 || x >= width || y >= height) ? 0 : at(x, y);
    }
    friend bool operator==(const TestImage&, const TestImage&) = default;
};

// Rows of text, all the same length: '.' or ' ' is 0, '#' or 'X' is 1, a digit is that value.
inline TestImage imageFromText(std::initializer_list<std::string_view> rows) {
    const int h = static_cast<int>(rows.size());
    const int w = h == 0 ? 0 : static_cast<int>(rows.begin()->size());
    TestImage image(w, h);
    int y = 0;
    for (const std::string_view row : rows) {
        for (int x = 0; x < w && x < static_cast<int>(row.size()); ++x) {
            const char c = row[static_cast<std::size_t>(x)];
            image.at(x, y) = (c == '#' || c == 'X') ? 1
                             : (c >= '0' && c <= '9') ? static_cast<std::uint8_t>(c - '0')
                                                      : 0;
        }
        ++y;
    }
    return image;
}

inline std::string imageToText(const TestImage& image) {
    std::string text;
    for (int y = 0; y < image.height; ++y) {
        text += '\n';
        for (int x = 0; x < image.width; ++x) {
            const std::uint8_t v = image.at(x, y);
            text += v == 0 ? '.' : v == 1 ? '#' : static_cast<char>('0' + (v % 10));
        }
    }
    return text;
}

// gtest prints images as text.
inline void PrintTo(const TestImage& image, std::ostream* os) { *os << imageToText(image); }

// Foreground (non-zero) 8-neighbours of (x, y).
inline int foregroundNeighbours(const TestImage& image, int x, int y) {
    int n = 0;
    for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
            if ((dx != 0 || dy != 0) && image.get(x + dx, y + dy) != 0) ++n;
        }
    }
    return n;
}

inline int foregroundCount(const TestImage& image) {
    int n = 0;
    for (const std::uint8_t v : image.pixels) n += v != 0;
    return n;
}

// Every foreground pixel of `inner` is foreground in `outer`.
inline bool isSubset(const TestImage& inner, const TestImage& outer) {
    for (std::size_t i = 0; i < inner.pixels.size(); ++i) {
        if (inner.pixels[i] != 0 && outer.pixels[i] == 0) return false;
    }
    return true;
}

// Number of 8-connected components of the foreground.
int componentCount8(const TestImage& image);

}  // namespace pickline::test
