// Fuzz target: a model card (algorithms/segmentation/dnn/model_card.hpp), parsed and checked as
// at start-up, without loading a model. A card that parses obeys the format's rules, and its
// summary for pickline --check can be written.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "algorithms/core/labels.hpp"
#include "algorithms/segmentation/dnn/model_card.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace pickline::segmentation;
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    auto card = parseModelCard(text, "fuzz.card.toml");
    if (!card) {
        PICKLINE_FUZZ_CHECK(card.error().message()[0] != '\0');
        return 0;
    }
    const ModelCard& c = *card;
    PICKLINE_FUZZ_CHECK(c.sha256.size() == 64 && !c.model.empty() && c.model.find('/') == std::string::npos);
    PICKLINE_FUZZ_CHECK(c.input.width >= 1 && c.input.width <= ModelCard::kMaxSide);
    PICKLINE_FUZZ_CHECK(c.input.height >= 1 && c.input.height <= ModelCard::kMaxSide);
    PICKLINE_FUZZ_CHECK(c.input.scale > 0.0);
    for (double s : c.input.stdDev) PICKLINE_FUZZ_CHECK(s > 0.0);
    if (c.kind == ModelKind::kDetection) {
        const ModelCard::Detection& d = c.detection;
        PICKLINE_FUZZ_CHECK(c.classCount() >= 1 && c.classCount() <= ModelCard::kMaxDetectionClasses);
        for (const std::string& name : d.classes) PICKLINE_FUZZ_CHECK(!name.empty());
        PICKLINE_FUZZ_CHECK(d.rows >= 1 && d.rows <= ModelCard::kMaxRows);
        PICKLINE_FUZZ_CHECK(d.confidence >= 0.0 && d.confidence < 1.0 && d.iou > 0.0 && d.iou <= 1.0);
        PICKLINE_FUZZ_CHECK(!describeModelCard(c, "  ").empty());
        return 0;
    }
    PICKLINE_FUZZ_CHECK(c.output.width >= 1 && c.output.width <= ModelCard::kMaxSide);
    PICKLINE_FUZZ_CHECK(c.output.height >= 1 && c.output.height <= ModelCard::kMaxSide);
    PICKLINE_FUZZ_CHECK(c.classCount() >= 1 && c.classCount() <= pickline::kLabelCount);
    for (std::uint8_t l : c.output.labels) PICKLINE_FUZZ_CHECK(l < pickline::kLabelCount);
    PICKLINE_FUZZ_CHECK(c.output.decision == DecisionKind::kArgmax
                            ? c.output.thresholds.empty()
                            : c.output.thresholds.size() == c.output.labels.size());
    PICKLINE_FUZZ_CHECK(!describeModelCard(c, "  ").empty());
    return 0;
}
