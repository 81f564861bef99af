// Whole-file PNG reads into owned images for the tools, through PngReader (drivers/image_io).
// Tool code: allocates per call, sized from the file.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "algorithms/core/error.hpp"
#include "algorithms/core/image_view.hpp"

namespace pickline {

struct OwnedLabelImage {
    int width = 0;
    int height = 0;
    std::vector<std::uint8_t> pixels;
    ConstLabelView view() const { return ConstLabelView::packed(pixels.data(), width, height); }
};

struct OwnedColourImage {
    int width = 0;
    int height = 0;
    std::vector<Rgb8> pixels;
    ColourView view() { return ColourView::packed(pixels.data(), width, height); }
};

Expected<OwnedLabelImage> readLabelPng(const std::string& path);   // 8-bit grey
Expected<OwnedColourImage> readColourPng(const std::string& path); // any 8-bit PNG, as RGB

}  // namespace pickline
