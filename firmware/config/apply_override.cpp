// Command-line overrides (`--replay DIR` sets camera.replay_dir): the same checks as the file, and
// the flag recorded as the key's origin so later messages name it.
#include <array>
#include <charconv>
#include <string>

#include "firmware/config/config.hpp"
#include "firmware/config/config_schema.hpp"
#include "firmware/config/key_checks.hpp"

namespace pickline {

namespace {

// Numbers and booleans as a person types them; anything else stays text for the key's checks.
RawValue rawFromText(const KeySpec& spec, std::string_view text) {
    RawValue raw;
    raw.text = std::string(text);
    const char* begin = text.data();
    const char* end = text.data() + text.size();
    if (spec.kind == ValueKind::kBool && (text == "true" || text == "false")) {
        raw.type = RawValue::Type::kBool;
        raw.flag = text == "true";
    } else if (spec.kind == ValueKind::kInteger || spec.kind == ValueKind::kReal) {
        std::int64_t integer = 0;
        double real = 0.0;
        const bool hex = text.starts_with("0x");
        const auto asInteger = hex ? std::from_chars(begin + 2, end, integer, 16)
                                   : std::from_chars(begin, end, integer);
        if (asInteger.ec == std::errc() && asInteger.ptr == end && !text.empty()) {
            raw.type = RawValue::Type::kInteger;
            raw.integer = integer;
        } else if (const auto asReal = std::from_chars(begin, end, real);
                   asReal.ec == std::errc() && asReal.ptr == end) {
            raw.type = RawValue::Type::kReal;
            raw.real = real;
        }
    }
    return raw;
}

}  // namespace

Status applyOverride(Config& config, std::string_view dottedKey, std::string_view text,
                     const char* flag) {
    const std::size_t dot = dottedKey.find('.');
    const std::string_view section = dottedKey.substr(0, dot);
    const std::string_view key = dot == std::string_view::npos ? "" : dottedKey.substr(dot + 1);
    std::array<SectionBinding, kBuiltinSectionCount> bindings{};
    bindBuiltinSections(config, bindings);
    for (const SectionBinding& b : bindings) {
        if (section != b.spec->name) {
            continue;
        }
        for (const KeySpec& spec : b.spec->keys) {
            if (key != spec.key) {
                continue;
            }
            const KeyPlace place{flag, b.spec->name, {}};
            PICKLINE_TRY(applyRawValue(spec, place, rawFromText(spec, text), b.object));
            config.origins.push_back({std::string(dottedKey), flag});
            return {};
        }
    }
    return PICKLINE_FAIL(ErrorCode::kInvalidArgument, "%s: no configuration key %.*s", flag,
                         static_cast<int>(dottedKey.size()), dottedKey.data());
}

const char* originOf(const Config& config, std::string_view dottedKey) {
    // The last entry wins: an override comes after the file's line.
    for (auto it = config.origins.rbegin(); it != config.origins.rend(); ++it) {
        if (it->key == dottedKey) {
            return it->where.c_str();
        }
    }
    return nullptr;
}

}  // namespace pickline
