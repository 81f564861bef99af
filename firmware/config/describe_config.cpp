// describeConfig: the effective configuration as `section.key = value` lines, from the schema.
#include <array>
#include <cstdio>
#include <string>

#include "firmware/config/config.hpp"
#include "firmware/config/config_schema.hpp"
#include "firmware/config/key_checks.hpp"

namespace pickline {

namespace {

std::string tomlString(std::string_view text) {
    std::string out = "\"";
    for (const char c : text) {
        const auto u = static_cast<unsigned char>(c);
        if (c == '"' || c == '\\') {
            out += '\\';
            out += c;
        } else if (u < 0x20 || u == 0x7f) {
            char escaped[8];
            std::snprintf(escaped, sizeof escaped, "\\u%04x", u);
            out += escaped;
        } else {
            out += c;
        }
    }
    return out + "\"";
}

std::string enumName(const KeySpec& spec, std::int64_t value) {
    for (const EnumName& n : spec.names) {
        if (n.value == value) {
            return tomlString(n.name);
        }
    }
    return concat({"\"<invalid ", std::to_string(value), ">\""});
}

// A TOML float keeps its point ("550.0") so that it reads back as the same type.
std::string tomlReal(double value) {
    std::string text = formatReal(value);
    if (text.find_first_of(".eEn") == std::string::npos) {
        text += ".0";
    }
    return text;
}

void describeSection(const SectionSpec& section, const void* object, std::string& out) {
    for (const KeySpec& spec : section.keys) {
        out += section.name;
        out += '.';
        out += spec.key;
        out += " = ";
        out += formatKeyValue(spec, object);
        out += '\n';
    }
}

}  // namespace

std::string formatKeyValue(const KeySpec& spec, const void* object) {
    FieldValue v;
    spec.read(object, v);
    switch (spec.kind) {
        case ValueKind::kBool:
            return v.flag ? "true" : "false";
        case ValueKind::kInteger:
            return std::to_string(v.integer);
        case ValueKind::kReal:
            return tomlReal(v.real);
        case ValueKind::kString:
        case ValueKind::kName:
        case ValueKind::kPath:
            return tomlString(v.text);
        case ValueKind::kEnum:
            return enumName(spec, v.integer);
    }
    return "?";
}

std::string describeConfig(const Config& config, std::span<const SectionBinding> sections) {
    const std::span<const SectionSpec> builtins = builtinSections();
    const auto objects = builtinSectionObjects(config);
    std::string out;
    for (std::size_t i = 0; i < builtins.size(); ++i) {
        describeSection(builtins[i], objects[i], out);
    }
    for (const SectionBinding& b : sections) {
        if (b.spec != nullptr && b.object != nullptr && b.ownerTag == b.spec->ownerTag) {
            describeSection(*b.spec, b.object, out);
        }
    }
    return out;
}

std::string describeConfig(const Config& config) {
    return describeConfig(config, {});
}

}  // namespace pickline
