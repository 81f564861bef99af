#include "tools/evaluate/json_fields.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <utility>

namespace pickline {

Expected<nlohmann::json> parseJsonText(const std::string& text, const std::string& what) {
    nlohmann::json parsed = nlohmann::json::parse(text, nullptr, false);
    if (parsed.is_discarded()) {
        return PICKLINE_FAIL(ErrorCode::kParse, "%s: not valid JSON", what.c_str());
    }
    return parsed;
}

Expected<std::string> readTextFile(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        return PICKLINE_FAIL(ErrorCode::kNotFound, "%s: cannot open the file", path.c_str());
    }
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad()) {
        return PICKLINE_FAIL(ErrorCode::kIo, "%s: read failed", path.c_str());
    }
    return text.str();
}

JsonFields::JsonFields(const nlohmann::json& object, std::string where)
    : object_(object), where_(std::move(where)) {}

Status JsonFields::requireObject() const {
    if (!object_.is_object()) {
        return PICKLINE_FAIL(ErrorCode::kFormat, "%s: expected a JSON object", where_.c_str());
    }
    return {};
}

bool JsonFields::has(const char* key) const {
    return object_.is_object() && object_.contains(key);
}

std::string JsonFields::child(const char* key) const {
    const bool topLevel = where_.find(": ") == std::string::npos;
    return where_ + (topLevel ? ": " : ".") + key;
}

Expected<const nlohmann::json*> JsonFields::find(const char* key) const {
    PICKLINE_TRY(requireObject());
    const auto it = object_.find(key);
    if (it == object_.end()) {
        return PICKLINE_FAIL(ErrorCode::kNotFound, "%s: missing", child(key).c_str());
    }
    return &*it;
}

Expected<double> JsonFields::number(const char* key) const {
    auto value = find(key);
    if (!value) return std::unexpected(value.error());
    if (!(*value)->is_number()) {
        return PICKLINE_FAIL(ErrorCode::kFormat, "%s: expected a number", child(key).c_str());
    }
    const double x = (*value)->get<double>();
    if (!std::isfinite(x)) {
        return PICKLINE_FAIL(ErrorCode::kFormat, "%s: not finite", child(key).c_str());
    }
    return x;
}

Expected<std::int64_t> JsonFields::integer(const char* key) const {
    auto value = find(key);
    if (!value) return std::unexpected(value.error());
    const nlohmann::json& v = **value;
    if (v.is_number_unsigned()) {
        const auto u = v.get<std::uint64_t>();
        if (u > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) {
            return PICKLINE_FAIL(ErrorCode::kOutOfRange, "%s: too large", child(key).c_str());
        }
        return static_cast<std::int64_t>(u);
    }
    if (!v.is_number_integer()) {
        return PICKLINE_FAIL(ErrorCode::kFormat, "%s: expected a whole number",
                             child(key).c_str());
    }
    return v.get<std::int64_t>();
}

Expected<bool> JsonFields::boolean(const char* key) const {
    auto value = find(key);
    if (!value) return std::unexpected(value.error());
    if (!(*value)->is_boolean()) {
        return PICKLINE_FAIL(ErrorCode::kFormat, "%s: expected true or false", child(key).c_str());
    }
    return (*value)->get<bool>();
}

Expected<std::string> JsonFields::string(const char* key) const {
    auto value = find(key);
    if (!value) return std::unexpected(value.error());
    if (!(*value)->is_string()) {
        return PICKLINE_FAIL(ErrorCode::kFormat, "%s: expected a string", child(key).c_str());
    }
    return (*value)->get<std::string>();
}

Expected<Eigen::Vector3d> JsonFields::vec3(const char* key) const {
    auto value = find(key);
    if (!value) return std::unexpected(value.error());
    const nlohmann::json& v = **value;
    bool ok = v.is_array() && v.size() == 3;
    Eigen::Vector3d out = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; ok && i < 3; ++i) {
        ok = v[i].is_number();
        if (ok) {
            out[static_cast<Eigen::Index>(i)] = v[i].get<double>();
            ok = std::isfinite(out[static_cast<Eigen::Index>(i)]);
        }
    }
    if (!ok) {
        return PICKLINE_FAIL(ErrorCode::kFormat, "%s: expected an array of 3 finite numbers",
                             child(key).c_str());
    }
    return out;
}

Expected<std::optional<double>> JsonFields::optionalNumber(const char* key) const {
    if (!has(key)) return std::optional<double>();
    auto x = number(key);
    if (!x) return std::unexpected(x.error());
    return std::optional<double>(*x);
}

Expected<std::optional<std::int64_t>> JsonFields::optionalInteger(const char* key) const {
    if (!has(key)) return std::optional<std::int64_t>();
    auto x = integer(key);
    if (!x) return std::unexpected(x.error());
    return std::optional<std::int64_t>(*x);
}

Expected<std::optional<Eigen::Vector3d>> JsonFields::optionalVec3(const char* key) const {
    if (!has(key)) return std::optional<Eigen::Vector3d>();
    auto x = vec3(key);
    if (!x) return std::unexpected(x.error());
    return std::optional<Eigen::Vector3d>(*x);
}

Expected<const nlohmann::json*> JsonFields::array(const char* key) const {
    auto value = find(key);
    if (!value) return std::unexpected(value.error());
    if (!(*value)->is_array()) {
        return PICKLINE_FAIL(ErrorCode::kFormat, "%s: expected an array", child(key).c_str());
    }
    return *value;
}

Expected<const nlohmann::json*> JsonFields::optionalArray(const char* key) const {
    if (!has(key)) return static_cast<const nlohmann::json*>(nullptr);
    return array(key);
}

Expected<const nlohmann::json*> JsonFields::objectMember(const char* key) const {
    auto value = find(key);
    if (!value) return std::unexpected(value.error());
    if (!(*value)->is_object()) {
        return PICKLINE_FAIL(ErrorCode::kFormat, "%s: expected an object", child(key).c_str());
    }
    return *value;
}

}  // namespace pickline
