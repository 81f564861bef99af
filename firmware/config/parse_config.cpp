// parseConfig: the adapter to toml++, the only file that sees it. toml++ is built here with
// TOML_EXCEPTIONS=0 so that syntax errors come back as values, and header-only because Debian's
// compiled libtomlplusplus carries only the throwing parser (toml::v3::ex::parse).
#include <toml++/toml.h>

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "algorithms/core/toml_text.hpp"
#include "firmware/config/config.hpp"
#include "firmware/config/config_schema.hpp"
#include "firmware/config/key_checks.hpp"
#include "firmware/config/nearest_name.hpp"

static_assert(!TOML_EXCEPTIONS, "the configuration reader expects toml++ without exceptions");

namespace pickline {

namespace {

// A configuration is a page of text; anything much larger is not one.
constexpr std::size_t kMaxConfigBytes = 1u << 20;

// The first error by position in the file wins, so messages do not depend on table order.
class FirstError {
public:
    void offer(std::uint32_t line, std::uint32_t column, Error error) {
        const bool earlier = !error_ || line < line_ || (line == line_ && column < column_);
        if (earlier) {
            line_ = line;
            column_ = column;
            error_.emplace(error);
        }
    }
    bool any() const { return error_.has_value(); }
    Error take() const { return *error_; }

private:
    std::uint32_t line_ = 0;
    std::uint32_t column_ = 0;
    std::optional<Error> error_;
};

struct Reader {
    const char* sourceName;
    std::string_view baseDir;
    std::vector<SectionBinding> bindings;
    Config* config;
    FirstError first;

    std::string where(std::uint32_t line) const {
        return concat({sourceName, ":", std::to_string(line)});
    }
};

Status checkText(std::string_view text, const char* sourceName) {
    if (text.size() > kMaxConfigBytes) {
        return PICKLINE_FAIL(ErrorCode::kFormat,
                             "%s: %zu bytes is too large for a configuration file (at most %zu)",
                             sourceName, text.size(), kMaxConfigBytes);
    }
    if (text.find_first_not_of(" \t\r\n") == std::string_view::npos) {
        return PICKLINE_FAIL(ErrorCode::kFormat,
                             "%s: empty file (%zu bytes, no settings); start from "
                             "board/generic-aarch64/pickline.toml",
                             sourceName, text.size());
    }
    std::uint32_t line = 0;
    const std::size_t offset = binaryByteOffset(text, line);
    if (offset != 0) {
        return PICKLINE_FAIL(ErrorCode::kParse,
                             "%s:%u: binary data (byte 0x%02x at offset %zu); not a TOML text file",
                             sourceName, line, static_cast<unsigned char>(text[offset - 1]),
                             offset - 1);
    }
    const std::size_t nonAscii = nonAsciiOffset(text, line);
    if (nonAscii != 0) {
        return PICKLINE_FAIL(ErrorCode::kParse,
                             "%s:%u: byte 0x%02x outside a comment; the configuration is ASCII "
                             "(UTF-8 only in comments)",
                             sourceName, line, static_cast<unsigned char>(text[nonAscii - 1]));
    }
    return {};
}

std::string_view trimmed(std::string_view s) {
    const std::size_t first = s.find_first_not_of(" \t\r");
    if (first == std::string_view::npos) {
        return {};
    }
    const std::size_t last = s.find_last_not_of(" \t\r");
    return s.substr(first, last - first + 1);
}

// "camera" for a line "[camera]", "" for anything else (arrays of tables included).
std::string_view headerName(std::string_view line) {
    const std::string_view t = trimmed(line.substr(0, line.find('#')));
    if (t.size() < 3 || t.front() != '[' || t.back() != ']' || t[1] == '[') {
        return {};
    }
    return trimmed(t.substr(1, t.size() - 2));
}

bool definesKey(std::string_view line, std::string_view key) {
    const std::string_view t = trimmed(line);
    return t.starts_with(key) && trimmed(t.substr(key.size())).starts_with("=");
}

// Where toml++'s "redefined" name was first written: the section in effect at `line` and the line
// of the first definition (0 when not found, e.g. for quoted or dotted keys).
struct FirstDefinition {
    std::string section;
    std::uint32_t line = 0;
};

FirstDefinition firstDefinition(std::string_view text, std::uint32_t line, std::string_view name,
                                bool table) {
    std::vector<std::string_view> lines;
    for (std::size_t start = 0; start <= text.size();) {
        const std::size_t end = std::min(text.find('\n', start), text.size());
        lines.push_back(text.substr(start, end - start));
        start = end + 1;
    }
    FirstDefinition found;
    for (std::size_t i = 0; i + 1 < line && i < lines.size(); ++i) {
        if (!headerName(lines[i]).empty()) {
            found.section = headerName(lines[i]);
        }
    }
    std::string section;
    for (std::size_t i = 0; i + 1 < line && i < lines.size(); ++i) {
        const std::string_view header = headerName(lines[i]);
        if (!header.empty()) {
            section = header;
        }
        const bool match =
            table ? header == name
                  : section == found.section && header.empty() && definesKey(lines[i], name);
        if (match) {
            found.line = static_cast<std::uint32_t>(i + 1);
            return found;
        }
    }
    return found;
}

// "duplicate key camera.source (first set at line 2)" from toml++'s "cannot redefine existing
// string 'source'".
std::string duplicateMessage(std::string_view what, std::string_view text, std::uint32_t line) {
    const std::size_t open = what.find('\'');
    const std::size_t close = what.rfind('\'');
    if (open == std::string_view::npos || close <= open) {
        return concat({"duplicate key or table: ", what});
    }
    const std::string_view name = what.substr(open + 1, close - open - 1);
    const bool table = what.starts_with("table header");
    const FirstDefinition first = firstDefinition(text, line, name, table);
    std::string message;
    if (table) {
        message = concat({"duplicate section [", name, "]"});
    } else {
        message = concat({"duplicate key ", first.section, first.section.empty() ? "" : ".", name});
    }
    if (first.line != 0) {
        message += concat({" (first at line ", std::to_string(first.line), ")"});
    }
    return message + (table ? "; each section may appear once" : "; each key may appear once");
}

// toml++'s words, with a hint at the usual cause.
Error syntaxError(const toml::parse_error& e, std::string_view text, const char* sourceName) {
    std::string what(e.description());
    const std::string_view noise = "Error while parsing ";
    if (what.starts_with(noise)) {
        what.erase(0, noise.size());
    }
    const std::uint32_t line = e.source().begin.line;
    if (what.find("cannot redefine existing") != std::string::npos) {
        return Error::make(ErrorCode::kParse, "%s:%u: %s", sourceName, line,
                           duplicateMessage(what, text, line).c_str());
    }
    std::string hint;
    if (what.find("end-of-file") != std::string::npos) {
        hint = " (file ends early: truncated?)";
    } else if (what.starts_with("string") || what.find("unterminated") != std::string::npos) {
        hint = " (unterminated string?)";
    } else if (what.starts_with("table header")) {
        hint = " (unterminated table header? write [section])";
    } else if (what.find("utf-8") != std::string::npos) {
        hint = " (not UTF-8 text: binary data?)";
    }
    return Error::make(ErrorCode::kParse, "%s:%u: malformed TOML at column %u: %s%s", sourceName,
                       line, e.source().begin.column, what.c_str(), hint.c_str());
}

RawValue rawValue(const toml::node& node) {
    RawValue raw;
    switch (node.type()) {
        case toml::node_type::boolean:
            raw.type = RawValue::Type::kBool;
            raw.flag = node.as_boolean()->get();
            break;
        case toml::node_type::integer:
            raw.type = RawValue::Type::kInteger;
            raw.integer = node.as_integer()->get();
            break;
        case toml::node_type::floating_point:
            raw.type = RawValue::Type::kReal;
            raw.real = node.as_floating_point()->get();
            break;
        case toml::node_type::string:
            raw.type = RawValue::Type::kString;
            raw.text = node.as_string()->get();
            break;
        case toml::node_type::array:
            raw.type = RawValue::Type::kArray;
            break;
        case toml::node_type::table:
            raw.type = RawValue::Type::kTable;
            break;
        default:
            raw.type = RawValue::Type::kDateTime;
            break;
    }
    return raw;
}

const SectionBinding* findSection(const Reader& r, std::string_view name) {
    for (const SectionBinding& b : r.bindings) {
        if (name == b.spec->name) {
            return &b;
        }
    }
    return nullptr;
}

const KeySpec* findKey(const SectionSpec& spec, std::string_view key) {
    for (const KeySpec& k : spec.keys) {
        if (key == k.key) {
            return &k;
        }
    }
    return nullptr;
}

// "; did you mean max_depth_mm?" or "; max_depth_mm belongs in [registration]", or nothing.
std::string keyHint(const Reader& r, const SectionSpec& section, std::string_view key) {
    std::vector<std::string_view> names;
    for (const KeySpec& k : section.keys) {
        names.emplace_back(k.key);
    }
    const std::size_t near = nearestName(key, names);
    if (near != kNoNearestName) {
        return concat({"; did you mean ", names[near], "?"});
    }
    for (const SectionBinding& b : r.bindings) {
        if (findKey(*b.spec, key) != nullptr) {
            return concat({"; ", key, " belongs in [", b.spec->name, "]"});
        }
    }
    return concat({"; [", section.name, "] has no such key (docs/configuration.md)"});
}

std::string sectionList(const Reader& r) {
    std::string out;
    for (const SectionBinding& b : r.bindings) {
        out += out.empty() ? "" : ", ";
        out += b.spec->name;
    }
    return out;
}

void readKey(Reader& r, const SectionBinding& section, const toml::key& key,
             const toml::node& node) {
    const std::uint32_t line = key.source().begin.line;
    const std::uint32_t column = key.source().begin.column;
    const std::string where = r.where(line);
    const KeySpec* spec = findKey(*section.spec, key.str());
    if (spec == nullptr && node.is_table()) {
        r.first.offer(
            line, column,
            Error::make(ErrorCode::kInvalidArgument,
                        "%s: unknown table %s.%s; [%s] holds plain keys only", where.c_str(),
                        section.spec->name, std::string(key.str()).c_str(), section.spec->name));
        return;
    }
    if (spec == nullptr) {
        r.first.offer(line, column,
                      Error::make(ErrorCode::kInvalidArgument, "%s: unknown key %s.%s%s",
                                  where.c_str(), section.spec->name, std::string(key.str()).c_str(),
                                  keyHint(r, *section.spec, key.str()).c_str()));
        return;
    }
    const KeyPlace place{where, section.spec->name, r.baseDir};
    const Status applied = applyRawValue(*spec, place, rawValue(node), section.object);
    if (!applied) {
        r.first.offer(line, column, applied.error());
        return;
    }
    r.config->origins.push_back({concat({section.spec->name, ".", spec->key}), where});
}

void readSection(Reader& r, const toml::key& key, const toml::node& node) {
    const std::uint32_t line = key.source().begin.line;
    const std::uint32_t column = key.source().begin.column;
    const std::string name(key.str());
    const SectionBinding* section = findSection(r, name);
    if (section == nullptr) {
        std::vector<std::string_view> names;
        for (const SectionBinding& b : r.bindings) {
            names.emplace_back(b.spec->name);
        }
        const std::size_t near = nearestName(name, names);
        const std::string hint = near != kNoNearestName
                                     ? concat({"did you mean [", names[near], "]?"})
                                     : concat({"known sections: ", sectionList(r)});
        r.first.offer(line, column,
                      Error::make(ErrorCode::kInvalidArgument, "%s: unknown section [%s]; %s",
                                  r.where(line).c_str(), name.c_str(), hint.c_str()));
        return;
    }
    const toml::table* table = node.as_table();
    if (table == nullptr) {
        const std::string problem = node.is_array()
                                        ? concat({"an array ([[", name, "]] or a list)"})
                                        : std::string(rawTypeName(rawValue(node).type));
        r.first.offer(
            line, column,
            Error::make(ErrorCode::kFormat, "%s: %s must be a [%s] table, not %s",
                        r.where(line).c_str(), name.c_str(), name.c_str(), problem.c_str()));
        return;
    }
    r.config->origins.push_back({name, r.where(line)});
    for (auto&& [k, v] : *table) {
        readKey(r, *section, k, v);
    }
}

// A key before the first [section] header.
void readTopLevelKey(Reader& r, const toml::key& key) {
    const std::uint32_t line = key.source().begin.line;
    std::string home;
    for (const SectionBinding& b : r.bindings) {
        if (findKey(*b.spec, key.str()) != nullptr) {
            home = concat({"; it belongs in [", b.spec->name, "]"});
            break;
        }
    }
    if (home.empty()) {
        home = concat({"; every key belongs in a section: ", sectionList(r)});
    }
    r.first.offer(
        line, key.source().begin.column,
        Error::make(ErrorCode::kInvalidArgument, "%s: unknown key %s outside any section%s",
                    r.where(line).c_str(), std::string(key.str()).c_str(), home.c_str()));
}

Status checkBindings(const std::vector<SectionBinding>& bindings) {
    for (std::size_t i = 0; i < bindings.size(); ++i) {
        const SectionBinding& b = bindings[i];
        if (b.spec == nullptr || b.object == nullptr || b.ownerTag != b.spec->ownerTag) {
            return PICKLINE_FAIL(ErrorCode::kInternal,
                                 "configuration section %zu bound to an object of another type", i);
        }
        PICKLINE_TRY(checkSection(*b.spec));
        for (std::size_t j = 0; j < i; ++j) {
            if (std::string_view(b.spec->name) == bindings[j].spec->name) {
                return PICKLINE_FAIL(ErrorCode::kInternal,
                                     "configuration section [%s] is bound twice", b.spec->name);
            }
        }
    }
    return {};
}

}  // namespace

Expected<Config> parseConfig(std::string_view text, const char* sourceName,
                             const ParseOptions& options) {
    PICKLINE_TRY(checkText(text, sourceName));
    toml::parse_result parsed = toml::parse(text, std::string_view(sourceName));
    if (!parsed) {
        return std::unexpected(syntaxError(parsed.error(), text, sourceName));
    }
    const toml::table& root = parsed.table();
    if (root.empty()) {
        return PICKLINE_FAIL(ErrorCode::kFormat,
                             "%s: empty configuration (only comments or blank lines)", sourceName);
    }
    Config config;
    config.sourceName = sourceName;
    Reader r{sourceName, options.baseDir, {}, &config, {}};
    std::array<SectionBinding, kBuiltinSectionCount> builtins{};
    const std::size_t count = bindBuiltinSections(config, builtins);
    r.bindings.assign(builtins.begin(), builtins.begin() + static_cast<std::ptrdiff_t>(count));
    r.bindings.insert(r.bindings.end(), options.sections.begin(), options.sections.end());
    PICKLINE_TRY(checkBindings(r.bindings));
    for (auto&& [key, node] : root) {
        if (node.is_table() || node.is_array() || findSection(r, key.str()) != nullptr) {
            readSection(r, key, node);
        } else {
            readTopLevelKey(r, key);
        }
    }
    if (r.first.any()) {
        return std::unexpected(r.first.take());
    }
    return config;
}

Expected<Config> parseConfig(std::string_view text, const char* sourceName) {
    return parseConfig(text, sourceName, ParseOptions{});
}

}  // namespace pickline
