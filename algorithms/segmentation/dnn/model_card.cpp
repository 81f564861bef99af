// The model card reader: the adapter to toml++ for cards, built like the configuration's
// (firmware/config/parse_config.cpp): header-only and without exceptions, so that a malformed
// card comes back as a value; the bytes are checked first (algorithms/core/toml_text.hpp).
#include <toml++/toml.h>

#include "algorithms/segmentation/dnn/model_card.hpp"

#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <fstream>
#include <initializer_list>

#include "algorithms/core/labels.hpp"
#include "algorithms/core/toml_text.hpp"

static_assert(!TOML_EXCEPTIONS, "the model card reader expects toml++ without exceptions");

namespace pickline::segmentation {

namespace {

using Keys = std::initializer_list<std::string_view>;

// Errors of one card: "<source>:<line>: <key>: <what>".
struct CardReader {
    const char* sourceName;

    Error at(std::uint32_t line, std::string_view key, const char* format, ...) const
        __attribute__((format(printf, 4, 5))) {
        char what[192];
        va_list args;
        va_start(args, format);
        std::vsnprintf(what, sizeof what, format, args);
        va_end(args);
        return Error::make(ErrorCode::kFormat, "%s:%u: %.*s: %s", sourceName, line, static_cast<int>(key.size()),
                           key.data(), what);
    }
};

std::string joined(Keys keys) {
    std::string out;
    for (std::string_view k : keys) {
        if (!out.empty()) out += ", ";
        out += k;
    }
    return out;
}

std::string dotted(std::string_view section, std::string_view key) {
    std::string out(section);
    if (!out.empty()) out += '.';
    out += key;
    return out;
}

// Every key of `table` must be one of `known` (a misspelt key would otherwise be ignored).
Status onlyKnownKeys(const CardReader& r, const toml::table& table, std::string_view section, Keys known) {
    for (auto&& [key, node] : table) {
        bool ok = false;
        for (std::string_view k : known) ok = ok || key.str() == k;
        if (!ok) {
            char where[40] = "a model card";
            if (!section.empty()) {
                std::snprintf(where, sizeof where, "[%.*s]", static_cast<int>(section.size()), section.data());
            }
            return std::unexpected(r.at(key.source().begin.line, dotted(section, key.str()), "unknown key; %s has: %s",
                                        where, joined(known).c_str()));
        }
    }
    return {};
}

Expected<const toml::node*> required(const CardReader& r, const toml::table& table, std::string_view section,
                                     std::string_view key) {
    const toml::node* node = table.get(key);
    if (node == nullptr) {
        return std::unexpected(r.at(table.source().begin.line, dotted(section, key), "missing (required)"));
    }
    return node;
}

Expected<std::string> stringKey(const CardReader& r, const toml::table& table, std::string_view section,
                                std::string_view key) {
    auto node = required(r, table, section, key);
    if (!node) return std::unexpected(node.error());
    const toml::value<std::string>* s = (*node)->as_string();
    if (s == nullptr) {
        return std::unexpected(r.at((*node)->source().begin.line, dotted(section, key), "must be a string"));
    }
    return s->get();
}

// One of `names`: its index.
Expected<int> choiceKey(const CardReader& r, const toml::table& table, std::string_view section,
                        std::string_view key, Keys names) {
    auto text = stringKey(r, table, section, key);
    if (!text) return std::unexpected(text.error());
    int i = 0;
    for (std::string_view n : names) {
        if (*text == n) return i;
        ++i;
    }
    return std::unexpected(r.at(table.get(key)->source().begin.line, dotted(section, key),
                                "unknown value \"%s\"; one of %s", text->c_str(), joined(names).c_str()));
}

Expected<std::int64_t> integerKey(const CardReader& r, const toml::table& table, std::string_view section,
                                  std::string_view key, std::int64_t lo, std::int64_t hi) {
    auto node = required(r, table, section, key);
    if (!node) return std::unexpected(node.error());
    const toml::value<std::int64_t>* v = (*node)->as_integer();
    const std::uint32_t line = (*node)->source().begin.line;
    if (v == nullptr) return std::unexpected(r.at(line, dotted(section, key), "must be an integer"));
    if (v->get() < lo || v->get() > hi) {
        return std::unexpected(r.at(line, dotted(section, key), "%lld is outside %lld..%lld",
                                    static_cast<long long>(v->get()), static_cast<long long>(lo),
                                    static_cast<long long>(hi)));
    }
    return v->get();
}

// A finite number (integer or float) from a node.
bool numberOf(const toml::node& node, double& out) {
    if (const auto* f = node.as_floating_point()) {
        out = f->get();
    } else if (const auto* i = node.as_integer()) {
        out = static_cast<double>(i->get());
    } else {
        return false;
    }
    return std::isfinite(out);
}

Expected<double> positiveNumberKey(const CardReader& r, const toml::table& table, std::string_view section,
                                   std::string_view key) {
    auto node = required(r, table, section, key);
    if (!node) return std::unexpected(node.error());
    double v = 0.0;
    if (!numberOf(**node, v) || !(v > 0.0)) {
        return std::unexpected(r.at((*node)->source().begin.line, dotted(section, key),
                                    "must be a finite number above 0"));
    }
    return v;
}

// An array of exactly `count` finite numbers (count 0: any length from 1), each checked by `ok`.
Expected<std::vector<double>> numbersKey(const CardReader& r, const toml::table& table, std::string_view section,
                                         std::string_view key, std::size_t count, bool (*ok)(double),
                                         const char* rule) {
    auto node = required(r, table, section, key);
    if (!node) return std::unexpected(node.error());
    const std::uint32_t line = (*node)->source().begin.line;
    const toml::array* a = (*node)->as_array();
    if (a == nullptr || a->size() != count) {
        return std::unexpected(r.at(line, dotted(section, key), "must be an array of %zu numbers", count));
    }
    std::vector<double> out;
    for (const toml::node& e : *a) {
        double v = 0.0;
        if (!numberOf(e, v) || !ok(v)) {
            return std::unexpected(r.at(line, dotted(section, key), "element %zu must be %s", out.size(), rule));
        }
        out.push_back(v);
    }
    return out;
}

bool isHexDigest(std::string_view s) {
    if (s.size() != 64) return false;
    for (char c : s) {
        const bool hex = (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F');
        if (!hex) return false;
    }
    return true;
}

Expected<const toml::table*> tableKey(const CardReader& r, const toml::table& root, std::string_view key,
                                      bool optional) {
    const toml::node* node = root.get(key);
    if (node == nullptr) {
        if (optional) return nullptr;
        return std::unexpected(Error::make(ErrorCode::kFormat, "%s: missing section [%.*s] (required)",
                                           r.sourceName, static_cast<int>(key.size()), key.data()));
    }
    const toml::table* t = node->as_table();
    if (t == nullptr) {
        return std::unexpected(r.at(node->source().begin.line, key, "must be a section [%.*s]",
                                    static_cast<int>(key.size()), key.data()));
    }
    return t;
}

Status readTop(const CardReader& r, const toml::table& root, ModelCard& card) {
    PICKLINE_TRY(onlyKnownKeys(r, root, "", {"card", "kind", "model", "sha256", "input", "output", "provenance"}));
    const toml::node* version = root.get("card");
    if (version == nullptr) {
        return std::unexpected(r.at(1, "card", "missing (required): the card format version, card = %d",
                                    ModelCard::kVersion));
    }
    if (const auto* v = version->as_integer(); v == nullptr || v->get() != ModelCard::kVersion) {
        return std::unexpected(r.at(version->source().begin.line, "card",
                                    "unknown card format version; this pickline reads card = %d",
                                    ModelCard::kVersion));
    }
    auto kind = choiceKey(r, root, "", "kind", {"segmentation", "detection"});
    if (!kind) return std::unexpected(kind.error());
    card.kind = static_cast<ModelKind>(*kind);
    auto model = stringKey(r, root, "", "model");
    if (!model) return std::unexpected(model.error());
    if (model->empty() || model->find('/') != std::string::npos || *model == "." || *model == "..") {
        return std::unexpected(r.at(root.get("model")->source().begin.line, "model",
                                    "must be the model's file name beside the card, without a folder"));
    }
    card.model = *model;
    auto sha = stringKey(r, root, "", "sha256");
    if (!sha) return std::unexpected(sha.error());
    if (!isHexDigest(*sha)) {
        return std::unexpected(r.at(root.get("sha256")->source().begin.line, "sha256",
                                    "must be 64 hex digits (sha256sum of the model file)"));
    }
    card.sha256 = *sha;
    for (char& c : card.sha256) c = static_cast<char>(c >= 'A' && c <= 'F' ? c - 'A' + 'a' : c);
    return {};
}

Status readInput(const CardReader& r, const toml::table& t, ModelCard::Input& in) {
    constexpr std::string_view s = "input";
    PICKLINE_TRY(onlyKnownKeys(r, t, s, {"width", "height", "channel_order", "scale", "mean", "std", "resize",
                                         "layout"}));
    auto w = integerKey(r, t, s, "width", 1, ModelCard::kMaxSide);
    if (!w) return std::unexpected(w.error());
    auto h = integerKey(r, t, s, "height", 1, ModelCard::kMaxSide);
    if (!h) return std::unexpected(h.error());
    auto order = choiceKey(r, t, s, "channel_order", {"rgb", "bgr"});
    if (!order) return std::unexpected(order.error());
    auto scale = positiveNumberKey(r, t, s, "scale");
    if (!scale) return std::unexpected(scale.error());
    auto mean = numbersKey(r, t, s, "mean", 3, [](double) { return true; }, "a finite number");
    if (!mean) return std::unexpected(mean.error());
    auto sd = numbersKey(r, t, s, "std", 3, [](double v) { return v > 0.0; }, "a finite number above 0");
    if (!sd) return std::unexpected(sd.error());
    auto resize = choiceKey(r, t, s, "resize", {"area", "linear", "nearest"});
    if (!resize) return std::unexpected(resize.error());
    auto layout = choiceKey(r, t, s, "layout", {"nchw"});
    if (!layout) return std::unexpected(layout.error());
    in.width = static_cast<int>(*w);
    in.height = static_cast<int>(*h);
    in.channelOrder = static_cast<ChannelOrder>(*order);
    in.scale = *scale;
    for (int c = 0; c < 3; ++c) {
        in.mean[static_cast<std::size_t>(c)] = (*mean)[static_cast<std::size_t>(c)];
        in.stdDev[static_cast<std::size_t>(c)] = (*sd)[static_cast<std::size_t>(c)];
    }
    in.resize = static_cast<ResizeKind>(*resize);
    return {};
}

// Class names in output channel order, each a label of labels.hpp, each once.
Status readClasses(const CardReader& r, const toml::table& t, ModelCard::Output& out) {
    auto node = required(r, t, "output", "classes");
    if (!node) return std::unexpected(node.error());
    const std::uint32_t line = (*node)->source().begin.line;
    const toml::array* a = (*node)->as_array();
    if (a == nullptr || a->empty() || a->size() > static_cast<std::size_t>(kLabelCount)) {
        return std::unexpected(r.at(line, "output.classes", "must be an array of 1 to %d class names", kLabelCount));
    }
    std::string known;
    for (int l = 0; l < kLabelCount; ++l) known += std::string(l == 0 ? "" : ", ") + labelName(static_cast<std::uint8_t>(l));
    for (const toml::node& e : *a) {
        const toml::value<std::string>* name = e.as_string();
        if (name == nullptr) return std::unexpected(r.at(line, "output.classes", "must hold strings only"));
        int label = -1;
        for (int l = 0; l < kLabelCount; ++l) {
            if (name->get() == labelName(static_cast<std::uint8_t>(l))) label = l;
        }
        if (label < 0) {
            return std::unexpected(r.at(line, "output.classes", "unknown class '%s'; known: %s",
                                        name->get().c_str(), known.c_str()));
        }
        for (std::uint8_t seen : out.labels) {
            if (seen == label) {
                return std::unexpected(r.at(line, "output.classes", "class '%s' is named twice", name->get().c_str()));
            }
        }
        out.labels.push_back(static_cast<std::uint8_t>(label));
    }
    return {};
}

// output.layout, which must be the one of the card's kind.
Status readOutputLayout(const CardReader& r, const toml::table& t, ModelKind kind) {
    auto layout = choiceKey(r, t, "output", "layout", {"nchw", "yolov5"});
    if (!layout) return std::unexpected(layout.error());
    const bool detection = *layout == 1;
    if (detection != (kind == ModelKind::kDetection)) {
        return std::unexpected(r.at(t.get("layout")->source().begin.line, "output.layout",
                                    "\"%s\" is not a layout of kind = \"%s\" (segmentation: \"nchw\", "
                                    "detection: \"yolov5\")",
                                    detection ? "yolov5" : "nchw", modelKindName(kind)));
    }
    return {};
}

Status readOutput(const CardReader& r, const toml::table& t, ModelCard::Output& out) {
    constexpr std::string_view s = "output";
    // The layout first: a card of the other kind has the other keys, and its layout says why.
    PICKLINE_TRY(readOutputLayout(r, t, ModelKind::kSegmentation));
    PICKLINE_TRY(onlyKnownKeys(r, t, s, {"layout", "width", "height", "classes", "decision", "thresholds"}));
    auto w = integerKey(r, t, s, "width", 1, ModelCard::kMaxSide);
    if (!w) return std::unexpected(w.error());
    auto h = integerKey(r, t, s, "height", 1, ModelCard::kMaxSide);
    if (!h) return std::unexpected(h.error());
    out.width = static_cast<int>(*w);
    out.height = static_cast<int>(*h);
    PICKLINE_TRY(readClasses(r, t, out));
    auto decision = choiceKey(r, t, s, "decision", {"argmax", "threshold"});
    if (!decision) return std::unexpected(decision.error());
    out.decision = static_cast<DecisionKind>(*decision);
    const toml::node* thresholds = t.get("thresholds");
    if (out.decision == DecisionKind::kArgmax) {
        if (thresholds != nullptr) {
            return std::unexpected(r.at(thresholds->source().begin.line, "output.thresholds",
                                        "only with decision = \"threshold\""));
        }
        return {};
    }
    auto v = numbersKey(r, t, s, "thresholds", out.labels.size(), [](double p) { return p >= 0.0 && p < 1.0; },
                        "a probability in [0, 1)");
    if (!v) {
        if (thresholds == nullptr) {
            return std::unexpected(r.at(t.source().begin.line, "output.thresholds",
                                        "missing: decision = \"threshold\" needs one per class"));
        }
        return std::unexpected(v.error());
    }
    out.thresholds = std::move(*v);
    return {};
}

// Detector class names: non-empty strings, each once (free names: a detector's classes are not
// the label map's).
Status readDetectionClasses(const CardReader& r, const toml::table& t, ModelCard::Detection& out) {
    auto node = required(r, t, "output", "classes");
    if (!node) return std::unexpected(node.error());
    const std::uint32_t line = (*node)->source().begin.line;
    const toml::array* a = (*node)->as_array();
    if (a == nullptr || a->empty() || a->size() > static_cast<std::size_t>(ModelCard::kMaxDetectionClasses)) {
        return std::unexpected(r.at(line, "output.classes", "must be an array of 1 to %d class names",
                                    ModelCard::kMaxDetectionClasses));
    }
    for (const toml::node& e : *a) {
        const toml::value<std::string>* name = e.as_string();
        if (name == nullptr || name->get().empty()) {
            return std::unexpected(r.at(line, "output.classes", "must hold non-empty strings only"));
        }
        for (const std::string& seen : out.classes) {
            if (seen == name->get()) {
                return std::unexpected(r.at(line, "output.classes", "class '%s' is named twice", seen.c_str()));
            }
        }
        out.classes.push_back(name->get());
    }
    return {};
}

Expected<double> fractionKey(const CardReader& r, const toml::table& t, std::string_view key, bool zeroOk,
                             bool oneOk) {
    auto node = required(r, t, "output", key);
    if (!node) return std::unexpected(node.error());
    double v = 0.0;
    const bool ok = numberOf(**node, v) && (zeroOk ? v >= 0.0 : v > 0.0) && (oneOk ? v <= 1.0 : v < 1.0);
    if (!ok) {
        return std::unexpected(r.at((*node)->source().begin.line, dotted("output", key), "must be a number in %s0, 1%s",
                                    zeroOk ? "[" : "(", oneOk ? "]" : ")"));
    }
    return v;
}

Status readDetectionOutput(const CardReader& r, const toml::table& t, ModelCard::Detection& out) {
    constexpr std::string_view s = "output";
    PICKLINE_TRY(readOutputLayout(r, t, ModelKind::kDetection));
    PICKLINE_TRY(onlyKnownKeys(r, t, s, {"layout", "classes", "rows", "letterbox", "confidence", "iou"}));
    PICKLINE_TRY(readDetectionClasses(r, t, out));
    auto rows = integerKey(r, t, s, "rows", 1, ModelCard::kMaxRows);
    if (!rows) return std::unexpected(rows.error());
    out.rows = static_cast<int>(*rows);
    auto letterbox = required(r, t, s, "letterbox");
    if (!letterbox) return std::unexpected(letterbox.error());
    const toml::value<bool>* b = (*letterbox)->as_boolean();
    if (b == nullptr) {
        return std::unexpected(r.at((*letterbox)->source().begin.line, "output.letterbox",
                                    "must be true (aspect kept, padded) or false (plain resize)"));
    }
    out.letterbox = b->get();
    auto confidence = fractionKey(r, t, "confidence", true, false);
    if (!confidence) return std::unexpected(confidence.error());
    out.confidence = *confidence;
    auto iou = fractionKey(r, t, "iou", false, true);
    if (!iou) return std::unexpected(iou.error());
    out.iou = *iou;
    return {};
}

Status readProvenance(const CardReader& r, const toml::table& t, ModelCard::Provenance& p) {
    constexpr std::string_view s = "provenance";
    PICKLINE_TRY(onlyKnownKeys(r, t, s, {"trained_on", "command", "seed"}));
    if (t.get("trained_on") != nullptr) {
        auto v = stringKey(r, t, s, "trained_on");
        if (!v) return std::unexpected(v.error());
        p.trainedOn = *v;
    }
    if (t.get("command") != nullptr) {
        auto v = stringKey(r, t, s, "command");
        if (!v) return std::unexpected(v.error());
        p.command = *v;
    }
    if (t.get("seed") != nullptr) {
        auto v = integerKey(r, t, s, "seed", INT64_MIN, INT64_MAX);
        if (!v) return std::unexpected(v.error());
        p.hasSeed = true;
        p.seed = *v;
    }
    return {};
}

Status checkBytes(std::string_view text, const char* sourceName) {
    if (text.size() > ModelCard::kMaxBytes) {
        return PICKLINE_FAIL(ErrorCode::kFormat, "%s: %zu bytes is too large for a model card (at most %zu)",
                             sourceName, text.size(), ModelCard::kMaxBytes);
    }
    std::uint32_t line = 0;
    if (const std::size_t at = binaryByteOffset(text, line); at != 0) {
        return PICKLINE_FAIL(ErrorCode::kParse, "%s:%u: binary data (byte 0x%02x at offset %zu); not a model card",
                             sourceName, line, static_cast<unsigned char>(text[at - 1]), at - 1);
    }
    if (const std::size_t at = nonAsciiOffset(text, line); at != 0) {
        return PICKLINE_FAIL(ErrorCode::kParse, "%s:%u: byte 0x%02x outside a comment; a model card is ASCII "
                             "(UTF-8 only in comments)",
                             sourceName, line, static_cast<unsigned char>(text[at - 1]));
    }
    return {};
}

}  // namespace

Expected<ModelCard> parseModelCard(std::string_view text, const char* sourceName) {
    PICKLINE_TRY(checkBytes(text, sourceName));
    toml::parse_result parsed = toml::parse(text, std::string_view(sourceName));
    if (!parsed) {
        const toml::parse_error& e = parsed.error();
        return PICKLINE_FAIL(ErrorCode::kParse, "%s:%u: malformed TOML at column %u: %.*s", sourceName,
                             e.source().begin.line, e.source().begin.column,
                             static_cast<int>(e.description().size()), e.description().data());
    }
    const toml::table& root = parsed.table();
    const CardReader r{sourceName};
    ModelCard card;
    PICKLINE_TRY(readTop(r, root, card));
    auto input = tableKey(r, root, "input", false);
    if (!input) return std::unexpected(input.error());
    PICKLINE_TRY(readInput(r, **input, card.input));
    auto output = tableKey(r, root, "output", false);
    if (!output) return std::unexpected(output.error());
    if (card.kind == ModelKind::kSegmentation) {
        PICKLINE_TRY(readOutput(r, **output, card.output));
    } else {
        PICKLINE_TRY(readDetectionOutput(r, **output, card.detection));
    }
    auto provenance = tableKey(r, root, "provenance", true);
    if (!provenance) return std::unexpected(provenance.error());
    if (*provenance != nullptr) PICKLINE_TRY(readProvenance(r, **provenance, card.provenance));
    return card;
}

std::string_view folderOf(std::string_view path) noexcept {
    const std::size_t slash = path.rfind('/');
    return slash == std::string_view::npos ? std::string_view{} : path.substr(0, slash + 1);
}

std::string modelCardPath(std::string_view modelPath) {
    const std::size_t folder = folderOf(modelPath).size();
    std::string_view stem = modelPath;
    const std::size_t dot = modelPath.rfind('.');
    if (dot != std::string_view::npos && dot > folder) stem = modelPath.substr(0, dot);
    return std::string(stem) + ".card.toml";
}

Expected<ModelCard> readModelCard(const std::string& cardPath) {
    std::ifstream in(cardPath, std::ios::binary);
    if (!in) {
        return PICKLINE_FAIL(ErrorCode::kNotFound,
                             "%s: cannot open the model card (every model needs NAME.card.toml beside "
                             "NAME.onnx; see docs/models.md)",
                             cardPath.c_str());
    }
    std::string text;
    text.resize(ModelCard::kMaxBytes + 1);
    in.read(text.data(), static_cast<std::streamsize>(text.size()));
    if (in.bad()) return PICKLINE_FAIL(ErrorCode::kIo, "%s: read failed", cardPath.c_str());
    text.resize(static_cast<std::size_t>(in.gcount()));
    return parseModelCard(text, cardPath.c_str());
}

const char* channelOrderName(ChannelOrder order) noexcept { return order == ChannelOrder::kRgb ? "rgb" : "bgr"; }

const char* resizeName(ResizeKind kind) noexcept {
    switch (kind) {
        case ResizeKind::kArea: return "area";
        case ResizeKind::kLinear: return "linear";
        case ResizeKind::kNearest: return "nearest";
    }
    return "unknown";
}

const char* decisionName(DecisionKind kind) noexcept {
    return kind == DecisionKind::kArgmax ? "argmax" : "threshold";
}

const char* modelKindName(ModelKind kind) noexcept {
    return kind == ModelKind::kSegmentation ? "segmentation" : "detection";
}

Status requireKind(const ModelCard& card, ModelKind expected, const char* cardPath) {
    if (card.kind == expected) return {};
    return PICKLINE_FAIL(ErrorCode::kFormat, "%s: kind: \"%s\", but this model is used as a %s model (kind = \"%s\")",
                         cardPath, modelKindName(card.kind), modelKindName(expected), modelKindName(expected));
}

namespace {

void describeSegmentation(const ModelCard& card, const char* indent, std::string& out) {
    char line[512];
    std::string classes;
    for (std::size_t c = 0; c < card.output.labels.size(); ++c) {
        classes += c == 0 ? "" : ", ";
        classes += labelName(card.output.labels[c]);
        if (card.output.decision == DecisionKind::kThreshold) {
            std::snprintf(line, sizeof line, " > %.3g", card.output.thresholds[c]);
            classes += line;
        }
    }
    std::snprintf(line, sizeof line, "%s  output %dx%d nchw, classes [%s], %s\n", indent, card.output.width,
                  card.output.height, classes.c_str(), decisionName(card.output.decision));
    out += line;
}

void describeProvenance(const ModelCard& card, const char* indent, std::string& out) {
    const ModelCard::Provenance& p = card.provenance;
    if (!p.trainedOn.empty()) out += std::string(indent) + "  trained on: " + p.trainedOn + "\n";
    if (!p.command.empty()) out += std::string(indent) + "  command: " + p.command + "\n";
    if (p.hasSeed) out += std::string(indent) + "  seed: " + std::to_string(p.seed) + "\n";
}


void describeDetection(const ModelCard& card, const char* indent, std::string& out) {
    const ModelCard::Detection& d = card.detection;
    std::string classes;
    for (std::size_t c = 0; c < d.classes.size(); ++c) classes += (c == 0 ? "" : ", ") + d.classes[c];
    char line[512];
    std::snprintf(line, sizeof line,
                  "%s  output yolov5 [1, %d, %d], classes [%.300s], %s, confidence > %.3g, iou > %.3g suppresses\n",
                  indent, d.rows, 5 + card.classCount(), classes.c_str(), d.letterbox ? "letterbox" : "plain resize",
                  d.confidence, d.iou);
    out += line;
}

}  // namespace

std::string describeModelCard(const ModelCard& card, const char* indent) {
    char line[512];
    std::string out;
    const ModelCard::Input& in = card.input;
    std::snprintf(line, sizeof line,
                  "%smodel card %d (%s): %s, sha256 %.16s...\n"
                  "%s  input %dx%d %s, scale %.9g, mean [%.4g, %.4g, %.4g], std [%.4g, %.4g, %.4g], resize %s, nchw\n",
                  indent, ModelCard::kVersion, modelKindName(card.kind), card.model.c_str(), card.sha256.c_str(),
                  indent, in.width, in.height, channelOrderName(in.channelOrder), in.scale, in.mean[0], in.mean[1],
                  in.mean[2], in.stdDev[0], in.stdDev[1], in.stdDev[2], resizeName(in.resize));
    out += line;
    if (card.kind == ModelKind::kDetection) {
        describeDetection(card, indent, out);
    } else {
        describeSegmentation(card, indent, out);
    }
    describeProvenance(card, indent, out);
    return out;
}


}  // namespace pickline::segmentation
