// Fuzz target: the firmware's targets file, JSON lines (tools/evaluate/targets_file.hpp), as the
// evaluator reads it.
#include <cstddef>
#include <cstdint>
#include <string>

#include "tests/fuzz/fuzz_support.hpp"
#include "tools/evaluate/targets_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    auto frames = pickline::parseTargetsText(text, "fuzz.jsonl");
    if (!frames) return 0;
    for (const auto& f : *frames) PICKLINE_FUZZ_CHECK(f.lineNumber >= 1);
    return 0;
}
