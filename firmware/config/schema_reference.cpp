// The key reference of docs/configuration.md, printed from the schema so the two cannot drift
// (tests/firmware/config/schema_reference_test.cpp compares them), and the schema's own checks.
#include <string>

#include "firmware/config/config_schema.hpp"
#include "firmware/config/key_checks.hpp"

namespace pickline {

namespace {

const char* typeName(ValueKind kind) {
    switch (kind) {
        case ValueKind::kBool:
            return "bool";
        case ValueKind::kInteger:
            return "integer";
        case ValueKind::kReal:
            return "number";
        case ValueKind::kString:
            return "string";
        case ValueKind::kName:
            return "name";
        case ValueKind::kPath:
            return "path";
        case ValueKind::kEnum:
            return "one of";
    }
    return "?";
}

std::string allowedText(const KeySpec& spec) {
    switch (spec.kind) {
        case ValueKind::kBool:
            return "true, false";
        case ValueKind::kInteger:
        case ValueKind::kReal:
            return concat({formatReal(spec.min), " to ", formatReal(spec.max)});
        case ValueKind::kString:
            return concat({"at most ", formatReal(spec.max), " characters"});
        case ValueKind::kName:
            return "snake_case";
        case ValueKind::kPath:
            return "relative to this file; empty: none";
        case ValueKind::kEnum:
            return joinNames(spec.names);
    }
    return "?";
}

// Table cells may not hold a bare '|'.
std::string cell(std::string_view text) {
    std::string out;
    for (const char c : text) {
        if (c == '|') {
            out += '\\';
        }
        out += c;
    }
    return out;
}

void sectionReference(const SectionSpec& section, std::string& out) {
    out += concat({"### [", section.name, "]\n\n", section.doc, ".\n\n"});
    out += "| key | type | default | allowed | unit | meaning | default from |\n";
    out += "| --- | --- | --- | --- | --- | --- | --- |\n";
    const void* defaults = section.defaults();
    for (const KeySpec& spec : section.keys) {
        out += concat({"| `", spec.key, "` | ", typeName(spec.kind), " | `",
                       cell(formatKeyValue(spec, defaults)), "` | ", cell(allowedText(spec)), " | ",
                       cell(spec.unit), " | ", cell(spec.doc), " | ", cell(spec.source), " |\n"});
    }
    out += "\n";
}

bool isSnakeKey(std::string_view key) {
    if (key.empty() || key.front() < 'a' || key.front() > 'z') {
        return false;
    }
    for (const char c : key) {
        if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_')) {
            return false;
        }
    }
    return true;
}

// The default must pass the key's own range or set, or the schema contradicts config.hpp.
bool defaultAllowed(const KeySpec& spec, const void* defaults) {
    FieldValue v;
    spec.read(defaults, v);
    switch (spec.kind) {
        case ValueKind::kInteger: {
            const auto d = static_cast<double>(v.integer);
            return d >= spec.min && d <= spec.max;
        }
        case ValueKind::kReal:
            return v.real >= spec.min && v.real <= spec.max;
        case ValueKind::kString:
        case ValueKind::kPath:
            return static_cast<double>(v.text.size()) <= spec.max;
        case ValueKind::kName:
            return isSnakeKey(v.text);
        case ValueKind::kEnum:
            for (const EnumName& n : spec.names) {
                if (n.value == v.integer) {
                    return true;
                }
            }
            return false;
        case ValueKind::kBool:
            return true;
    }
    return false;
}

}  // namespace

Status checkSection(const SectionSpec& spec) {
    if (!isSnakeKey(spec.name) || spec.defaults == nullptr) {
        return PICKLINE_FAIL(ErrorCode::kInternal, "configuration section \"%s\" is malformed",
                             spec.name);
    }
    const void* defaults = spec.defaults();
    for (std::size_t i = 0; i < spec.keys.size(); ++i) {
        const KeySpec& k = spec.keys[i];
        const bool number = k.kind == ValueKind::kInteger || k.kind == ValueKind::kReal;
        const bool fits = !number || (k.min >= k.fieldMin && k.max <= k.fieldMax);
        const bool ok = isSnakeKey(k.key) && k.ownerTag == spec.ownerTag && k.min <= k.max &&
                        fits && (k.kind != ValueKind::kEnum || !k.names.empty());
        if (!ok) {
            return PICKLINE_FAIL(ErrorCode::kInternal, "configuration key %s.%s is malformed",
                                 spec.name, k.key);
        }
        if (!defaultAllowed(k, defaults)) {
            return PICKLINE_FAIL(ErrorCode::kInternal,
                                 "configuration key %s.%s: default %s is outside its own range",
                                 spec.name, k.key, formatKeyValue(k, defaults).c_str());
        }
        for (std::size_t j = 0; j < i; ++j) {
            if (std::string_view(k.key) == spec.keys[j].key) {
                return PICKLINE_FAIL(ErrorCode::kInternal,
                                     "configuration key %s.%s is declared twice", spec.name, k.key);
            }
        }
    }
    return {};
}

std::string schemaReference(std::span<const SectionSpec* const> extra) {
    std::string out;
    for (const SectionSpec& section : builtinSections()) {
        sectionReference(section, out);
    }
    for (const SectionSpec* section : extra) {
        sectionReference(*section, out);
    }
    return out;
}

}  // namespace pickline
