// The configuration schema: every key is declared once, in a table of KeySpec, next to the C++
// field it fills. The table drives parsing, checking, describeConfig and the reference in
// docs/configuration.md. A crop pipeline binds its own params struct to a section of its own:
//
//     constexpr KeySpec kLitchiKeys[] = {
//         numberKey<&LitchiParams::minPoints>("min_points", 1, 1000, "points",
//                                             "DBSCAN core-point threshold", "litchi paper Sec.
//                                             II-C"),
//     };
//     constexpr SectionSpec kLitchiSection =
//         sectionOf<LitchiParams>("litchi_branch", "Fruit-bearing branch pipeline", kLitchiKeys);
//     ...
//     LitchiParams litchi;  // its defaults are the member initialisers
//     const SectionBinding extra[] = {bindSection(kLitchiSection, litchi)};
//     auto config = loadConfig(path, extra);
//
// Start-up code: strings and heap are fine here.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <type_traits>

#include "algorithms/core/error.hpp"
#include "firmware/config/config.hpp"

namespace pickline {

// What a key holds, as written in TOML.
enum class ValueKind : std::uint8_t {
    kBool,     // true / false
    kInteger,  // whole number (TOML integer), range-checked
    kReal,     // number (TOML float or integer), range-checked
    kString,   // free text, length-checked (device names)
    kName,     // snake_case identifier: [a-z][a-z0-9_]*
    kPath,     // file or folder; relative paths resolve against the configuration's folder
    kEnum,     // one of a fixed set of names
};

// One allowed name of an enum key and the enumerator value it stands for.
struct EnumName {
    const char* name;
    int value;
};

// A field's value in transit between TOML, the checks and the C++ struct. Which member is
// meaningful depends on the key's ValueKind (enums travel as `integer`).
struct FieldValue {
    bool flag = false;
    std::int64_t integer = 0;
    double real = 0.0;
    std::string text;
};

struct KeySpec {
    const char* key;  // snake_case, with the unit as suffix where there is one
    ValueKind kind;
    double min;  // numbers: inclusive range; strings, names: length range
    double max;
    std::span<const EnumName> names;  // kEnum only
    const char* unit;                 // "mm", "ms", "px", "bytes", ...; "" when none
    const char* doc;                  // one line: what it means
    const char* source;               // where the default comes from
    const void* ownerTag;             // the struct type the accessors below expect
    double fieldMin;                  // numbers: what the C++ field can hold, so that a range
    double fieldMax;                  // wider than its type is caught by checkSection
    void (*read)(const void* object, FieldValue& out);
    void (*write)(void* object, const FieldValue& in);
};

struct SectionSpec {
    const char* name;  // the TOML table: [name]
    const char* doc;
    std::span<const KeySpec> keys;
    const void* ownerTag;
    const void* (*defaults)();  // a default-constructed owner, for the reference
};

// A section's schema together with the object its keys fill.
struct SectionBinding {
    const SectionSpec* spec;
    void* object;
    const void* ownerTag;  // must equal spec->ownerTag
};

namespace schema_detail {

template <typename T>
inline constexpr char kTypeTag = 0;

template <typename O, typename F>
O ownerOf(F O::*);
template <typename O, typename F>
F fieldOf(F O::*);

template <auto M>
using Owner = decltype(ownerOf(M));
template <auto M>
using Field = decltype(fieldOf(M));

template <auto M>
void readField(const void* object, FieldValue& out) {
    using F = Field<M>;
    const F& f = static_cast<const Owner<M>*>(object)->*M;
    if constexpr (std::is_same_v<F, bool>) {
        out.flag = f;
    } else if constexpr (std::is_enum_v<F> || std::is_integral_v<F>) {
        out.integer = static_cast<std::int64_t>(f);
    } else if constexpr (std::is_floating_point_v<F>) {
        out.real = static_cast<double>(f);
    } else {
        out.text = f;
    }
}

// Values reach here only after their range checks, so the narrowing casts cannot overflow.
template <auto M>
void writeField(void* object, const FieldValue& in) {
    using F = Field<M>;
    F& f = static_cast<Owner<M>*>(object)->*M;
    if constexpr (std::is_same_v<F, bool>) {
        f = in.flag;
    } else if constexpr (std::is_enum_v<F> || std::is_integral_v<F>) {
        f = static_cast<F>(in.integer);
    } else if constexpr (std::is_floating_point_v<F>) {
        f = static_cast<F>(in.real);
    } else {
        f = in.text;
    }
}

template <typename T>
const void* defaultsOf() {
    static const T kDefaults{};
    return &kDefaults;
}

template <auto M>
constexpr KeySpec makeKey(const char* key, ValueKind kind, double min, double max,
                          std::span<const EnumName> names, const char* unit, const char* doc,
                          const char* source) {
    using F = Field<M>;
    double fieldMin = 0.0;
    double fieldMax = 0.0;
    if constexpr (std::is_arithmetic_v<F> && !std::is_same_v<F, bool>) {
        fieldMin = static_cast<double>(std::numeric_limits<F>::lowest());
        fieldMax = static_cast<double>(std::numeric_limits<F>::max());
    }
    return KeySpec{key,           kind,     min,
                   max,           names,    unit,
                   doc,           source,   &kTypeTag<Owner<M>>,
                   fieldMin,      fieldMax, &readField<M>,
                   &writeField<M>};
}

}  // namespace schema_detail

// A whole number (int, uint32_t, size_t fields) or a real number (double, float fields) in
// [min, max] `unit`.
template <auto M>
constexpr KeySpec numberKey(const char* key, double min, double max, const char* unit,
                            const char* doc, const char* source) {
    using F = schema_detail::Field<M>;
    static_assert(std::is_arithmetic_v<F> && !std::is_same_v<F, bool>, "numberKey needs a number");
    constexpr ValueKind kind = std::is_floating_point_v<F> ? ValueKind::kReal : ValueKind::kInteger;
    return schema_detail::makeKey<M>(key, kind, min, max, {}, unit, doc, source);
}

template <auto M>
constexpr KeySpec boolKey(const char* key, const char* doc, const char* source) {
    static_assert(std::is_same_v<schema_detail::Field<M>, bool>, "boolKey needs a bool");
    return schema_detail::makeKey<M>(key, ValueKind::kBool, 0, 1, {}, "", doc, source);
}

// Free text of at most `maxLength` characters (empty allowed).
template <auto M>
constexpr KeySpec stringKey(const char* key, double maxLength, const char* doc,
                            const char* source) {
    static_assert(std::is_same_v<schema_detail::Field<M>, std::string>, "stringKey needs a string");
    return schema_detail::makeKey<M>(key, ValueKind::kString, 0, maxLength, {}, "", doc, source);
}

// A snake_case identifier of 1 to 63 characters.
template <auto M>
constexpr KeySpec nameKey(const char* key, const char* doc, const char* source) {
    static_assert(std::is_same_v<schema_detail::Field<M>, std::string>, "nameKey needs a string");
    return schema_detail::makeKey<M>(key, ValueKind::kName, 1, 63, {}, "", doc, source);
}

// A file or folder (empty: none); relative paths resolve against the configuration's folder.
template <auto M>
constexpr KeySpec pathKey(const char* key, const char* doc, const char* source) {
    static_assert(std::is_same_v<schema_detail::Field<M>, std::string>, "pathKey needs a string");
    return schema_detail::makeKey<M>(key, ValueKind::kPath, 0, 4095, {}, "", doc, source);
}

template <auto M>
constexpr KeySpec enumKey(const char* key, std::span<const EnumName> names, const char* doc,
                          const char* source) {
    static_assert(std::is_enum_v<schema_detail::Field<M>>, "enumKey needs an enum");
    return schema_detail::makeKey<M>(key, ValueKind::kEnum, 0, 0, names, "", doc, source);
}

template <typename T>
constexpr SectionSpec sectionOf(const char* name, const char* doc, std::span<const KeySpec> keys) {
    return SectionSpec{name, doc, keys, &schema_detail::kTypeTag<T>, &schema_detail::defaultsOf<T>};
}

template <typename T>
SectionBinding bindSection(const SectionSpec& spec, T& object) {
    return SectionBinding{&spec, &object, &schema_detail::kTypeTag<T>};
}

inline constexpr std::size_t kBuiltinSectionCount = 9;

// The sections of Config, in the order of the reference: camera, limits, registration, pipeline,
// link, gpio, output, trigger, hand_eye.
std::span<const SectionSpec> builtinSections();
// builtinSections() bound to the members of `config`; returns kBuiltinSectionCount, or 0 when
// `out` is too small.
std::size_t bindBuiltinSections(Config& config, std::span<SectionBinding> out);
// The members of `config` that builtinSections() describe, in the same order (read-only use).
std::array<const void*, kBuiltinSectionCount> builtinSectionObjects(const Config& config);

// A section table's own consistency: owner tags match, keys unique and snake_case, ranges ordered
// and within what the field's type holds, defaults inside their ranges and sets. kInternal on a
// broken table.
Status checkSection(const SectionSpec& spec);

// The value of one key of `object`, written as TOML ("replay", 1200, 550.0, true).
std::string formatKeyValue(const KeySpec& spec, const void* object);

// The reference of docs/configuration.md between its schema markers: one table per section with
// key, type, default, allowed values, unit, meaning and source. Built-ins, then `extra`.
std::string schemaReference(std::span<const SectionSpec* const> extra = {});

}  // namespace pickline
