// Fuzz target: a frame's ground truth, truth.json (tools/evaluate/truth.hpp), which the evaluator
// reads from replay folders of any origin.
#include <cstddef>
#include <cstdint>
#include <string>

#include "tests/fuzz/fuzz_support.hpp"
#include "tools/evaluate/truth.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    auto t = pickline::parseTruth(text, "fuzz.truth.json");
    if (!t) return 0;
    for (const auto& f : t->fruits) PICKLINE_FUZZ_CHECK(f.radius_mm > 0.0);
    for (const auto& b : t->branches) PICKLINE_FUZZ_CHECK(b.p0_mm != b.p1_mm && b.visible_px >= 0);
    return 0;
}
