// toml++ is used with TOML_EXCEPTIONS=0: parse errors come back as values. Debian's shared
// libtomlplusplus is built with exceptions, so its compiled parser has the other ABI; this file
// compiles the header-only parser instead of linking it.
#undef TOML_SHARED_LIB
#define TOML_SHARED_LIB 0
#undef TOML_HEADER_ONLY
#define TOML_HEADER_ONLY 1

#include "tools/scenegen/scene_file.hpp"

#include <cstring>
#include <fstream>
#include <initializer_list>
#include <sstream>

#include <toml++/toml.h>

namespace pickline::scenegen {

namespace {

// Reads typed values out of one table, remembering the first problem.
class TableReader {
public:
    TableReader(const toml::table* table, const char* name) : table_(table), name_(name) {}

    Status keysWithin(std::initializer_list<const char*> allowed) const {
        if (table_ == nullptr) return {};
        for (const auto& [key, node] : *table_) {
            bool known = false;
            for (const char* a : allowed) known = known || key.str() == a;
            if (!known) {
                return PICKLINE_FAIL(ErrorCode::kParse, "[%s] has no key '%.*s' (line %u)", name_,
                                     static_cast<int>(key.str().size()), key.str().data(),
                                     node.source().begin.line);
            }
        }
        return {};
    }

    Status number(const char* key, double& out) const {
        const toml::node* n = find(key);
        if (n == nullptr) return {};
        const std::optional<double> v = n->value<double>();
        if (!v) return wrongType(key, "a number");
        out = *v;
        return {};
    }
    Status integer(const char* key, int& out) const {
        const toml::node* n = find(key);
        if (n == nullptr) return {};
        const std::optional<std::int64_t> v = n->value<std::int64_t>();
        if (!v || *v < -1000000 || *v > 1000000000) return wrongType(key, "an integer");
        out = static_cast<int>(*v);
        return {};
    }
    Status integer64(const char* key, std::int64_t& out) const {
        const toml::node* n = find(key);
        if (n == nullptr) return {};
        const std::optional<std::int64_t> v = n->value<std::int64_t>();
        if (!v) return wrongType(key, "an integer");
        out = *v;
        return {};
    }
    Status boolean(const char* key, bool& out) const {
        const toml::node* n = find(key);
        if (n == nullptr) return {};
        const std::optional<bool> v = n->value<bool>();
        if (!v) return wrongType(key, "true or false");
        out = *v;
        return {};
    }
    Status text(const char* key, std::optional<std::string>& out) const {
        const toml::node* n = find(key);
        if (n == nullptr) return {};
        const std::optional<std::string> v = n->value<std::string>();
        if (!v) return wrongType(key, "a string");
        out = *v;
        return {};
    }
    // [lo, hi] pairs and [r, g, b] triples.
    Status numbers(const char* key, double* out, std::size_t count) const {
        const toml::node* n = find(key);
        if (n == nullptr) return {};
        const toml::array* a = n->as_array();
        if (a == nullptr || a->size() != count) return wrongType(key, count == 2 ? "[low, high]" : "[r, g, b]");
        for (std::size_t i = 0; i < count; ++i) {
            const std::optional<double> v = (*a)[i].value<double>();
            if (!v) return wrongType(key, "an array of numbers");
            out[i] = *v;
        }
        return {};
    }
    Status range(const char* key, Range& r) const {
        double v[2] = {r.lo, r.hi};
        PICKLINE_TRY(numbers(key, v, 2));
        r = {v[0], v[1]};
        return {};
    }
    Status countRange(const char* key, CountRange& r) const {
        double v[2] = {static_cast<double>(r.lo), static_cast<double>(r.hi)};
        PICKLINE_TRY(numbers(key, v, 2));
        if (v[0] != static_cast<double>(static_cast<int>(v[0])) || v[1] != static_cast<double>(static_cast<int>(v[1]))) {
            return wrongType(key, "[low, high] integers");
        }
        r = {static_cast<int>(v[0]), static_cast<int>(v[1])};
        return {};
    }
    Status colour(const char* key, Colour& c) const {
        double v[3] = {c.r, c.g, c.b};
        PICKLINE_TRY(numbers(key, v, 3));
        c = {v[0], v[1], v[2]};
        return {};
    }
    Status size(const char* key, int& w, int& h) const {
        double v[2] = {static_cast<double>(w), static_cast<double>(h)};
        PICKLINE_TRY(numbers(key, v, 2));
        if (v[0] < 0 || v[1] < 0 || v[0] > 8192 || v[1] > 8192 || v[0] != static_cast<double>(static_cast<int>(v[0])) ||
            v[1] != static_cast<double>(static_cast<int>(v[1]))) {
            return wrongType(key, "[width, height] in pixels");
        }
        w = static_cast<int>(v[0]);
        h = static_cast<int>(v[1]);
        return {};
    }

private:
    const toml::node* find(const char* key) const { return table_ == nullptr ? nullptr : table_->get(key); }
    Status wrongType(const char* key, const char* expected) const {
        const toml::node* n = find(key);
        return PICKLINE_FAIL(ErrorCode::kParse, "[%s] %s must be %s (line %u)", name_, key, expected,
                             n != nullptr ? n->source().begin.line : 0U);
    }
    const toml::table* table_;
    const char* name_;
};

TableReader section(const toml::table& root, const char* name) { return {root[name].as_table(), name}; }

Status readScene(const toml::table& root, SceneParams& p) {
    const TableReader t = section(root, "scene");
    PICKLINE_TRY(t.keysWithin({"crop", "sensor", "light", "view", "distance_mm", "close_aim_error_mm", "colour_noise",
                               "frame_interval_us"}));
    std::optional<std::string> light;
    PICKLINE_TRY(t.text("light", light));
    if (light) {
        auto l = parseLight(*light);
        if (!l) return std::unexpected(l.error());
        p.light = *l;
    }
    PICKLINE_TRY(t.range("distance_mm", p.distance_mm));
    PICKLINE_TRY(t.number("close_aim_error_mm", p.closeAimError_mm));
    PICKLINE_TRY(t.number("colour_noise", p.colourNoise));
    return t.integer64("frame_interval_us", p.frameInterval_us);
}

Status readObjects(const toml::table& root, SceneParams& p) {
    const TableReader c = section(root, "camera");
    PICKLINE_TRY(c.keysWithin({"colour_size", "depth_size"}));
    PICKLINE_TRY(c.size("colour_size", p.colourWidth, p.colourHeight));
    PICKLINE_TRY(c.size("depth_size", p.depthWidth, p.depthHeight));
    const TableReader k = section(root, "clusters");
    PICKLINE_TRY(k.keysWithin({"count", "fruits"}));
    PICKLINE_TRY(k.countRange("count", p.clusters));
    PICKLINE_TRY(k.countRange("fruits", p.fruitsPerCluster));
    const TableReader f = section(root, "fruit");
    PICKLINE_TRY(f.keysWithin({"radius_mm", "colour", "colour_variation", "touching_share"}));
    PICKLINE_TRY(f.range("radius_mm", p.fruitRadius_mm));
    PICKLINE_TRY(f.colour("colour", p.fruitColour));
    PICKLINE_TRY(f.number("colour_variation", p.fruitColourVariation));
    PICKLINE_TRY(f.number("touching_share", p.touchingShare));
    const TableReader w = section(root, "twig");
    PICKLINE_TRY(w.keysWithin({"radius_mm", "length_mm", "curl", "colour", "fruitless"}));
    PICKLINE_TRY(w.range("radius_mm", p.twigRadius_mm));
    PICKLINE_TRY(w.range("length_mm", p.twigLength_mm));
    PICKLINE_TRY(w.number("curl", p.twigCurl));
    PICKLINE_TRY(w.colour("colour", p.twigColour));
    PICKLINE_TRY(w.integer("fruitless", p.fruitlessTwigs));
    const TableReader m = section(root, "main_branch");
    PICKLINE_TRY(m.keysWithin({"count", "radius_mm", "colour"}));
    PICKLINE_TRY(m.integer("count", p.mainBranches));
    PICKLINE_TRY(m.range("radius_mm", p.mainBranchRadius_mm));
    PICKLINE_TRY(m.colour("colour", p.mainBranchColour));
    const TableReader l = section(root, "leaf");
    PICKLINE_TRY(l.keysWithin({"count", "length_mm", "width_mm", "colour", "midrib_colour"}));
    PICKLINE_TRY(l.integer("count", p.leaves));
    PICKLINE_TRY(l.range("length_mm", p.leafLength_mm));
    PICKLINE_TRY(l.range("width_mm", p.leafWidth_mm));
    PICKLINE_TRY(l.colour("colour", p.leafColour));
    PICKLINE_TRY(l.colour("midrib_colour", p.leafMidribColour));
    const TableReader b = section(root, "background");
    PICKLINE_TRY(b.keysWithin({"depth_mm", "sky_share", "sky_colour", "canopy_colour"}));
    PICKLINE_TRY(b.number("depth_mm", p.backgroundDepth_mm));
    PICKLINE_TRY(b.number("sky_share", p.skyShare));
    PICKLINE_TRY(b.colour("sky_colour", p.skyColour));
    return b.colour("canopy_colour", p.farCanopyColour);
}

Status readFaults(const toml::table& root, SceneParams& p) {
    const TableReader t = section(root, "faults");
    PICKLINE_TRY(t.keysWithin({"enabled", "noise_base_mm", "noise_per_m2_mm", "sun_noise_factor", "thin_twig_px",
                               "thin_twig_drop_probability", "grazing_cos", "flying_jump_mm", "flying_probability",
                               "min_range_mm", "max_range_mm", "misregistration_rotation_deg",
                               "misregistration_translation_mm"}));
    FaultParams& f = p.fault;
    PICKLINE_TRY(t.boolean("enabled", p.faults));
    PICKLINE_TRY(t.number("noise_base_mm", f.noiseBase_mm));
    PICKLINE_TRY(t.number("noise_per_m2_mm", f.noisePerM2_mm));
    PICKLINE_TRY(t.number("sun_noise_factor", f.sunNoiseFactor));
    PICKLINE_TRY(t.number("thin_twig_px", f.thinTwigPx));
    PICKLINE_TRY(t.number("thin_twig_drop_probability", f.thinTwigDropProbability));
    PICKLINE_TRY(t.number("grazing_cos", f.grazingCos));
    PICKLINE_TRY(t.number("flying_jump_mm", f.flyingJump_mm));
    PICKLINE_TRY(t.number("flying_probability", f.flyingProbability));
    PICKLINE_TRY(t.number("min_range_mm", f.minRange_mm));
    PICKLINE_TRY(t.number("max_range_mm", f.maxRange_mm));
    PICKLINE_TRY(t.number("misregistration_rotation_deg", f.misregistrationRotation_deg));
    return t.number("misregistration_translation_mm", f.misregistrationTranslation_mm);
}

Status checkTables(const toml::table& root) {
    for (const auto& [key, node] : root) {
        bool known = false;
        for (const char* s : {"scene", "camera", "clusters", "fruit", "twig", "main_branch", "leaf", "background", "faults"}) {
            known = known || key.str() == s;
        }
        if (!known || !node.is_table()) {
            return PICKLINE_FAIL(ErrorCode::kParse, "'%.*s' (line %u) is not a scene table: use [scene], [camera], "
                                 "[clusters], [fruit], [twig], [main_branch], [leaf], [background], [faults]",
                                 static_cast<int>(key.str().size()), key.str().data(), node.source().begin.line);
        }
    }
    return {};
}

template <typename T>
Expected<T> choose(std::optional<T> given, const toml::table& root, const char* key,
                   Expected<T> (*parse)(const std::string&)) {
    if (given) return *given;
    const std::optional<std::string> text = root["scene"][key].value<std::string>();
    if (!text) {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument, "no %s: give --%s or set %s in [scene]", key, key, key);
    }
    return parse(*text);
}

}  // namespace

Expected<SceneParams> parseSceneText(const std::string& text, const std::string& sourceName,
                                     std::optional<Crop> crop, std::optional<SensorKind> sensor,
                                     std::optional<View> view) {
    toml::parse_result parsed = toml::parse(text, sourceName);
    if (!parsed) {
        const toml::parse_error& e = parsed.error();
        return PICKLINE_FAIL(ErrorCode::kParse, "%s:%u:%u: %.*s", sourceName.c_str(), e.source().begin.line,
                             e.source().begin.column, static_cast<int>(e.description().size()), e.description().data());
    }
    const toml::table& root = parsed.table();
    auto fail = [&](Error e) { return std::unexpected(e.prefix("%s: ", sourceName.c_str())); };
    if (auto s = checkTables(root); !s) return fail(s.error());
    const Expected<Crop> c = choose(crop, root, "crop", &parseCrop);
    if (!c) return fail(c.error());
    Expected<View> v = View::kCanopy;
    if (view || root["scene"]["view"]) v = choose(view, root, "view", &parseView);
    if (!v) return fail(v.error());
    // The close shot is the D435i's (litchi long/close paper): it needs no --sensor.
    if (!sensor && !root["scene"]["sensor"] && *v == View::kClose) sensor = SensorKind::kD435i;
    const Expected<SensorKind> k = choose(sensor, root, "sensor", &parseSensor);
    if (!k) return fail(k.error());
    SceneParams p = defaultSceneParams(*c, *k, *v);
    if (auto s = readScene(root, p); !s) return fail(s.error());
    if (auto s = readObjects(root, p); !s) return fail(s.error());
    if (auto s = readFaults(root, p); !s) return fail(s.error());
    if (auto s = validateSceneParams(p); !s) return fail(s.error());
    return p;
}

Expected<SceneParams> loadSceneParams(const std::string& path, std::optional<Crop> crop,
                                      std::optional<SensorKind> sensor, std::optional<View> view) {
    if (path.empty()) {
        if (!sensor && view == View::kClose) sensor = SensorKind::kD435i;
        if (!crop || !sensor) {
            return PICKLINE_FAIL(ErrorCode::kInvalidArgument, "without a scene file both --crop and --sensor are needed");
        }
        SceneParams p = defaultSceneParams(*crop, *sensor, view.value_or(View::kCanopy));
        PICKLINE_TRY(validateSceneParams(p));
        return p;
    }
    std::ifstream in(path, std::ios::binary);
    if (!in) return PICKLINE_FAIL(ErrorCode::kNotFound, "scene file %s cannot be opened", path.c_str());
    std::ostringstream text;
    text << in.rdbuf();
    return parseSceneText(text.str(), path, crop, sensor, view);
}

}  // namespace pickline::scenegen
