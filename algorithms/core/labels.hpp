// Classes of the label map (REPLAY-FORMAT.md, labels.png).
#pragma once

#include <cstdint>

namespace pickline {

enum Label : std::uint8_t {
    kLabelBackground = 0,
    kLabelFruit = 1,
    kLabelTwig = 2,            // twig or branch: fruit-bearing or not, main branches too
    kLabelLeaf = 3,            // truth only; a three-class segmenter treats it as background
    kLabelBunch = 4,           // whole bunch with its stems, litchi close view
    kLabelStemBifurcation = 5, // bifurcate stem, litchi close view
};

inline constexpr int kLabelCount = 6;

const char* labelName(std::uint8_t label) noexcept;

}  // namespace pickline
