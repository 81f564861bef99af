#include "firmware/config/key_checks.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <vector>

#include "firmware/config/nearest_name.hpp"

namespace pickline {

namespace {

// A unit a person may write by habit, and how many of the key's unit it is.
struct UnitSpelling {
    const char* keyUnit;
    const char* written;
    double scale;
};

constexpr UnitSpelling kSpellings[] = {
    {"mm", "m", 1000.0},      {"mm", "cm", 10.0},          {"mm", "mm", 1.0},
    {"ms", "s", 1000.0},      {"ms", "ms", 1.0},           {"bytes", "B", 1.0},
    {"bytes", "KiB", 1024.0}, {"bytes", "MiB", 1048576.0}, {"bytes", "kB", 1000.0},
    {"bytes", "MB", 1e6},     {"px", "px", 1.0},
};

// The larger unit a bare number was probably meant in, when a value is out of range: metres for
// millimetres, seconds for milliseconds.
struct UnitSlip {
    const char* keyUnit;
    const char* meant;
    double scale;
};

constexpr UnitSlip kSlips[] = {{"mm", "metres", 1000.0}, {"ms", "seconds", 1000.0}};

std::string keyName(const KeySpec& spec, const KeyPlace& place) {
    std::string name(place.section);
    name += '.';
    name += spec.key;
    return name;
}

std::unexpected<Error> fail(ErrorCode code, const KeySpec& spec, const KeyPlace& place,
                            const std::string& problem) {
    const std::string name = keyName(spec, place);
    return std::unexpected(Error::make(code, "%.*s: %s %s", static_cast<int>(place.where.size()),
                                       place.where.data(), name.c_str(), problem.c_str()));
}

std::string quotedText(std::string_view text) {
    std::string out = "\"";
    for (const char c : text.substr(0, 40)) {
        const auto u = static_cast<unsigned char>(c);
        if (u < 0x20 || u == 0x7f) {
            out += '?';
        } else {
            out += c;
        }
    }
    if (text.size() > 40) {
        out += "...";
    }
    return out + "\"";
}

std::string unitSuffix(const KeySpec& spec) {
    return spec.unit[0] != '\0' ? concat({" ", spec.unit}) : std::string();
}

std::string unitInParentheses(const KeySpec& spec) {
    return spec.unit[0] != '\0' ? concat({" (", spec.unit, ")"}) : std::string();
}

std::string rangeText(const KeySpec& spec) {
    return concat({"[", formatReal(spec.min), ", ", formatReal(spec.max), "]", unitSuffix(spec)});
}

bool inRange(const KeySpec& spec, double v) {
    return v >= spec.min && v <= spec.max;
}

bool isWhole(double v) {
    return std::isfinite(v) && std::floor(v) == v;
}

// A number a person can write back: whole numbers without a fraction.
std::string suggestion(const KeySpec& spec, double v) {
    if (spec.kind == ValueKind::kInteger || isWhole(v)) {
        return formatReal(std::round(v));
    }
    return formatReal(v);
}

// "looks like metres; write 1200" when v in the larger unit lands inside the range.
bool slipHint(const KeySpec& spec, double v, std::string& hint) {
    for (const UnitSlip& slip : kSlips) {
        if (std::string_view(spec.unit) != slip.keyUnit) {
            continue;
        }
        const double scaled = v * slip.scale;
        const bool whole = spec.kind != ValueKind::kInteger || isWhole(scaled);
        if (!inRange(spec, v) && inRange(spec, scaled) && whole) {
            hint = concat({"looks like ", slip.meant, "; write ", suggestion(spec, scaled), " (",
                           spec.unit, ")"});
            return true;
        }
    }
    return false;
}

// Splits "1.2 m" into 1.2 and "m"; false when the text does not start with a number.
bool splitNumber(std::string_view text, double& number, std::string_view& unit) {
    while (!text.empty() && text.front() == ' ') {
        text.remove_prefix(1);
    }
    const char* end = text.data() + text.size();
    const auto [rest, ec] = std::from_chars(text.data(), end, number);
    if (ec != std::errc() || !std::isfinite(number)) {
        return false;
    }
    unit = std::string_view(rest, static_cast<std::size_t>(end - rest));
    while (!unit.empty() && unit.front() == ' ') {
        unit.remove_prefix(1);
    }
    while (!unit.empty() && unit.back() == ' ') {
        unit.remove_suffix(1);
    }
    return true;
}

std::string numberFromString(const KeySpec& spec, const std::string& text) {
    double number = 0.0;
    std::string_view unit;
    const std::string head = concat({"must be a plain number", spec.unit[0] != '\0' ? " of " : "",
                                     spec.unit, ", not the string ", quotedText(text)});
    if (!splitNumber(text, number, unit)) {
        return head;
    }
    if (unit.empty()) {
        return concat({head, "; write ", suggestion(spec, number), " without quotes"});
    }
    for (const UnitSpelling& s : kSpellings) {
        if (std::string_view(spec.unit) == s.keyUnit && unit == s.written) {
            return concat({head, "; the unit is in the key's name: write ", spec.key, " = ",
                           suggestion(spec, number * s.scale)});
        }
    }
    return concat({head, "; the unit is in the key's name (", spec.unit, ")"});
}

Expected<double> readNumber(const KeySpec& spec, const KeyPlace& place, const RawValue& raw) {
    switch (raw.type) {
        case RawValue::Type::kInteger:
            return static_cast<double>(raw.integer);
        case RawValue::Type::kReal:
            if (!std::isfinite(raw.real)) {
                return fail(ErrorCode::kOutOfRange, spec, place, "must be a finite number");
            }
            return raw.real;
        case RawValue::Type::kString:
            return fail(ErrorCode::kFormat, spec, place, numberFromString(spec, raw.text));
        default:
            break;
    }
    const char* wanted = spec.kind == ValueKind::kInteger ? "an integer" : "a number";
    return fail(
        ErrorCode::kFormat, spec, place,
        concat({"must be ", wanted, unitInParentheses(spec), ", got ", rawTypeName(raw.type)}));
}

Status applyNumber(const KeySpec& spec, const KeyPlace& place, const RawValue& raw,
                   FieldValue& out) {
    const auto number = readNumber(spec, place, raw);
    if (!number) {
        return std::unexpected(number.error());
    }
    const double v = *number;
    std::string hint;
    if (slipHint(spec, v, hint)) {
        return fail(ErrorCode::kOutOfRange, spec, place, concat({"= ", formatReal(v), " ", hint}));
    }
    if (spec.kind == ValueKind::kInteger && raw.type != RawValue::Type::kInteger) {
        return fail(
            ErrorCode::kFormat, spec, place,
            concat({"must be a whole number", unitInParentheses(spec), ", got ", formatReal(v)}));
    }
    if (!inRange(spec, v)) {
        return fail(
            ErrorCode::kOutOfRange, spec, place,
            concat({"= ", formatReal(v), unitSuffix(spec), " is out of range ", rangeText(spec)}));
    }
    out.integer = raw.type == RawValue::Type::kInteger ? raw.integer : 0;
    out.real = v;
    return {};
}

Status applyBool(const KeySpec& spec, const KeyPlace& place, const RawValue& raw, FieldValue& out) {
    if (raw.type == RawValue::Type::kBool) {
        out.flag = raw.flag;
        return {};
    }
    std::string problem = concat({"must be true or false, got ", rawTypeName(raw.type)});
    if (raw.type == RawValue::Type::kString) {
        problem += concat({" ", quotedText(raw.text), " (write true or false without quotes)"});
    }
    return fail(ErrorCode::kFormat, spec, place, problem);
}

Status needString(const KeySpec& spec, const KeyPlace& place, const RawValue& raw) {
    if (raw.type != RawValue::Type::kString) {
        std::string problem = concat({"must be a string, got ", rawTypeName(raw.type)});
        if (spec.kind == ValueKind::kEnum) {
            problem += concat({"; one of ", joinNames(spec.names), " in quotes"});
        }
        return fail(ErrorCode::kFormat, spec, place, problem);
    }
    for (const char c : raw.text) {
        const auto u = static_cast<unsigned char>(c);
        if (u < 0x20 || u == 0x7f) {
            return fail(ErrorCode::kFormat, spec, place, "contains a control character");
        }
    }
    if (spec.kind != ValueKind::kEnum && static_cast<double>(raw.text.size()) > spec.max) {
        return fail(ErrorCode::kOutOfRange, spec, place,
                    concat({"is ", std::to_string(raw.text.size()), " characters long; at most ",
                            formatReal(spec.max)}));
    }
    return {};
}

bool isSnakeName(std::string_view text) {
    if (text.empty() || text.front() < 'a' || text.front() > 'z') {
        return false;
    }
    for (const char c : text) {
        const bool ok = (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
        if (!ok) {
            return false;
        }
    }
    return true;
}

Status applyText(const KeySpec& spec, const KeyPlace& place, const RawValue& raw, FieldValue& out) {
    PICKLINE_TRY(needString(spec, place, raw));
    if (spec.kind == ValueKind::kName && !isSnakeName(raw.text)) {
        return fail(ErrorCode::kFormat, spec, place,
                    concat({"= ", quotedText(raw.text),
                            " must be a snake_case name: a-z first, then a-z, 0-9 or _"}));
    }
    out.text = raw.text;
    if (spec.kind == ValueKind::kPath && !out.text.empty() && !place.baseDir.empty()) {
        const std::filesystem::path p(out.text);
        if (p.is_relative()) {
            out.text = (std::filesystem::path(place.baseDir) / p).lexically_normal().string();
        }
    }
    return {};
}

Status applyEnum(const KeySpec& spec, const KeyPlace& place, const RawValue& raw, FieldValue& out) {
    PICKLINE_TRY(needString(spec, place, raw));
    std::vector<std::string_view> names;
    for (const EnumName& n : spec.names) {
        if (raw.text == n.name) {
            out.integer = n.value;
            return {};
        }
        names.emplace_back(n.name);
    }
    std::string problem =
        concat({"must be one of ", joinNames(spec.names), "; got ", quotedText(raw.text)});
    std::string lower = raw.text;
    for (char& c : lower) {
        c = (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c;
    }
    const std::size_t near = nearestName(lower, names);
    if (near != kNoNearestName) {
        problem += concat({" (did you mean ", names[near], "?)"});
    }
    return fail(ErrorCode::kOutOfRange, spec, place, problem);
}

}  // namespace

const char* rawTypeName(RawValue::Type type) {
    switch (type) {
        case RawValue::Type::kBool:
            return "a boolean";
        case RawValue::Type::kInteger:
            return "an integer";
        case RawValue::Type::kReal:
            return "a floating-point number";
        case RawValue::Type::kString:
            return "a string";
        case RawValue::Type::kArray:
            return "an array";
        case RawValue::Type::kTable:
            return "a table";
        case RawValue::Type::kDateTime:
            return "a date/time";
    }
    return "an unknown value";
}

Status applyRawValue(const KeySpec& spec, const KeyPlace& place, const RawValue& raw,
                     void* object) {
    FieldValue value;
    switch (spec.kind) {
        case ValueKind::kBool:
            PICKLINE_TRY(applyBool(spec, place, raw, value));
            break;
        case ValueKind::kInteger:
        case ValueKind::kReal:
            PICKLINE_TRY(applyNumber(spec, place, raw, value));
            break;
        case ValueKind::kString:
        case ValueKind::kName:
        case ValueKind::kPath:
            PICKLINE_TRY(applyText(spec, place, raw, value));
            break;
        case ValueKind::kEnum:
            PICKLINE_TRY(applyEnum(spec, place, raw, value));
            break;
    }
    spec.write(object, value);
    return {};
}

std::string concat(std::initializer_list<std::string_view> parts) {
    std::string out;
    for (const std::string_view p : parts) {
        out += p;
    }
    return out;
}

std::string joinNames(std::span<const EnumName> names) {
    std::string out;
    for (const EnumName& n : names) {
        if (!out.empty()) {
            out += ", ";
        }
        out += n.name;
    }
    return out;
}

std::string formatReal(double value) {
    // Whole numbers as integers ("4000000", not "4e+06"): they are read by people.
    if (isWhole(value) && std::fabs(value) < 1e15) {
        return std::to_string(static_cast<long long>(value));
    }
    char buffer[64];
    const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
    if (ec != std::errc()) {
        return "?";
    }
    return std::string(buffer, end);
}

}  // namespace pickline
