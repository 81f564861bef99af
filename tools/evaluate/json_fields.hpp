// Checked access to the members of one JSON object from an untrusted file. Every getter names the
// file and the key path in its error ("frames/000003.truth.json: objects[2].centre_mm: expected
// an array of 3 finite numbers"), and none of them can throw: types are checked before access.
// Tool code: may allocate.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "algorithms/core/error.hpp"

namespace pickline {

// Parses `text` with exceptions off; a syntax error names `what` (file, and line when given).
Expected<nlohmann::json> parseJsonText(const std::string& text, const std::string& what);

// Reads the whole file; a missing or unreadable file is an error naming it.
Expected<std::string> readTextFile(const std::string& path);

class JsonFields {
public:
    // `object` must outlive this reader; `where` is the prefix of every error ("file: objects[2]").
    JsonFields(const nlohmann::json& object, std::string where);

    // Fails unless the value is a JSON object.
    Status requireObject() const;

    bool has(const char* key) const;
    const std::string& where() const { return where_; }
    // "where.key" (or "where: key" at the top level), for nested readers.
    std::string child(const char* key) const;

    Expected<double> number(const char* key) const;            // finite number
    Expected<std::int64_t> integer(const char* key) const;     // whole number
    Expected<bool> boolean(const char* key) const;
    Expected<std::string> string(const char* key) const;
    Expected<Eigen::Vector3d> vec3(const char* key) const;     // array of 3 finite numbers
    // Absent key gives an empty optional; present but malformed is an error.
    Expected<std::optional<double>> optionalNumber(const char* key) const;
    Expected<std::optional<std::int64_t>> optionalInteger(const char* key) const;
    Expected<std::optional<Eigen::Vector3d>> optionalVec3(const char* key) const;
    // The member itself, which must be an array (or an object for `objectMember`).
    Expected<const nlohmann::json*> array(const char* key) const;
    Expected<const nlohmann::json*> optionalArray(const char* key) const;  // nullptr when absent
    Expected<const nlohmann::json*> objectMember(const char* key) const;

private:
    Expected<const nlohmann::json*> find(const char* key) const;

    const nlohmann::json& object_;
    std::string where_;
};

}  // namespace pickline
