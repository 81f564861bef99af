// Checks one key's value against its KeySpec and stores it: type, unit, range, allowed names,
// path resolution. Shared by the TOML reader and the command-line overrides, so both give the
// same messages.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <string>
#include <string_view>

#include "algorithms/core/error.hpp"
#include "firmware/config/config_schema.hpp"

namespace pickline {

// A value as written, before it meets its key.
struct RawValue {
    enum class Type : std::uint8_t { kBool, kInteger, kReal, kString, kArray, kTable, kDateTime };
    Type type = Type::kString;
    bool flag = false;
    std::int64_t integer = 0;
    double real = 0.0;
    std::string text;
};

// Where a value was written, for messages and relative paths.
struct KeyPlace {
    std::string_view where;    // "pickline.toml:12", or a flag ("--replay")
    std::string_view section;  // "camera"
    std::string_view baseDir;  // relative paths resolve against it; empty: kept as written
};

const char* rawTypeName(RawValue::Type type);

// Checks `raw` against `spec` and writes it into `object` (the struct the spec is bound to).
// Errors read "<where>: <section>.<key> <problem>".
Status applyRawValue(const KeySpec& spec, const KeyPlace& place, const RawValue& raw, void* object);

// The parts joined, for messages (GCC 12 warns falsely on `"literal" + std::string` chains).
std::string concat(std::initializer_list<std::string_view> parts);

// "replay, v4l2, libcamera"
std::string joinNames(std::span<const EnumName> names);

// TOML spelling of a number ("1200", "550.0", "0.25").
std::string formatReal(double value);

}  // namespace pickline
