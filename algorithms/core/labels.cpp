#include "algorithms/core/labels.hpp"

namespace pickline {

const char* labelName(std::uint8_t label) noexcept {
    switch (label) {
        case kLabelBackground: return "background";
        case kLabelFruit: return "fruit";
        case kLabelTwig: return "twig";
        case kLabelLeaf: return "leaf";
        case kLabelBunch: return "bunch";
        case kLabelStemBifurcation: return "stem_bifurcation";
        default: return "unknown";
    }
}

}  // namespace pickline
