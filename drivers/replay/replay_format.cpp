#include "drivers/replay/replay_format.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <set>

#include <nlohmann/json.hpp>

namespace pickline {

namespace {

using Json = nlohmann::ordered_json;

constexpr const char* kFormatName = "pickline-replay";

// ---------------------------------------------------------------------------------------------
// Files

Expected<std::string> readText(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        const int e = errno;
        return std::unexpected(Error::fromErrno(e == ENOENT ? ErrorCode::kNotFound : ErrorCode::kIo,
                                                e, "%s", path.c_str()));
    }
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (in.bad()) {
        return PICKLINE_FAIL(ErrorCode::kIo, "%s: read failed", path.c_str());
    }
    return text;
}

Status writeText(const std::string& path, const std::string& text) {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (f == nullptr) {
        return std::unexpected(Error::fromErrno(ErrorCode::kIo, errno, "%s", path.c_str()));
    }
    const std::size_t wrote = std::fwrite(text.data(), 1, text.size(), f);
    const int e = errno;
    if (std::fclose(f) != 0 || wrote != text.size()) {
        return std::unexpected(Error::fromErrno(ErrorCode::kIo, e, "%s: short write", path.c_str()));
    }
    return {};
}

Expected<Json> parseFile(const std::string& path) {
    auto text = readText(path);
    if (!text) return std::unexpected(text.error());
    if (text->empty()) {
        return PICKLINE_FAIL(ErrorCode::kParse, "%s: file is empty", path.c_str());
    }
    Json j = Json::parse(*text, nullptr, false);
    if (j.is_discarded()) {
        return PICKLINE_FAIL(ErrorCode::kParse, "%s: not valid JSON", path.c_str());
    }
    if (!j.is_object()) {
        return PICKLINE_FAIL(ErrorCode::kFormat, "%s: top level must be a JSON object",
                             path.c_str());
    }
    return j;
}

// ---------------------------------------------------------------------------------------------
// Typed access with messages that name the file and the key ("frames[3].colour").

class Fields {
public:
    Fields(const std::string& file, const Json& object, std::string where)
        : file_(file), object_(object), where_(std::move(where)) {}

    bool has(const char* key) const { return object_.contains(key); }

    Expected<const Json*> get(const char* key, bool (Json::*isType)() const noexcept,
                              const char* typeName) const {
        const auto it = object_.find(key);
        if (it == object_.end()) {
            return PICKLINE_FAIL(ErrorCode::kFormat, "%s: key \"%s\" is missing", file_.c_str(),
                                 path(key).c_str());
        }
        if (!((*it).*isType)()) {
            return PICKLINE_FAIL(ErrorCode::kFormat, "%s: key \"%s\" must be %s, got %s",
                                 file_.c_str(), path(key).c_str(), typeName, it->type_name());
        }
        return &*it;
    }

    Status string(const char* key, std::string& out) const {
        auto j = get(key, &Json::is_string, "a string");
        if (!j) return std::unexpected(j.error());
        out = (*j)->get_ref<const std::string&>();
        if (out.empty()) {
            return fail(key, "must not be empty");
        }
        return {};
    }

    Status integer(const char* key, std::int64_t& out) const {
        auto j = get(key, &Json::is_number_integer, "an integer");
        if (!j) return std::unexpected(j.error());
        if ((*j)->is_number_unsigned() && (*j)->get<std::uint64_t>() > INT64_MAX) {
            return fail(key, "is too large");
        }
        out = (*j)->get<std::int64_t>();
        return {};
    }

    Status integer(const char* key, int& out, std::int64_t lo, std::int64_t hi) const {
        std::int64_t v = 0;
        PICKLINE_TRY(integer(key, v));
        if (v < lo || v > hi) {
            return fail(key, "is outside its range");
        }
        out = static_cast<int>(v);
        return {};
    }

    Status number(const char* key, double& out) const {
        auto j = get(key, &Json::is_number, "a number");
        if (!j) return std::unexpected(j.error());
        out = (*j)->get<double>();
        if (!std::isfinite(out)) {
            return fail(key, "must be finite");
        }
        return {};
    }

    // A JSON array of exactly `count` numbers.
    Status numbers(const char* key, double* out, std::size_t count) const {
        auto j = get(key, &Json::is_array, "an array");
        if (!j) return std::unexpected(j.error());
        const Json& a = **j;
        if (a.size() != count) {
            return PICKLINE_FAIL(ErrorCode::kFormat, "%s: key \"%s\" must hold %zu numbers, has %zu",
                                 file_.c_str(), path(key).c_str(), count, a.size());
        }
        for (std::size_t i = 0; i < count; ++i) {
            if (!a[i].is_number()) {
                return PICKLINE_FAIL(ErrorCode::kFormat, "%s: key \"%s[%zu]\" must be a number, got %s",
                                     file_.c_str(), path(key).c_str(), i, a[i].type_name());
            }
            out[i] = a[i].get<double>();
        }
        return {};
    }

    Expected<Fields> object(const char* key) const {
        auto j = get(key, &Json::is_object, "an object");
        if (!j) return std::unexpected(j.error());
        return Fields(file_, **j, path(key));
    }

    Status fail(const char* key, const char* what) const {
        return PICKLINE_FAIL(ErrorCode::kFormat, "%s: key \"%s\" %s", file_.c_str(),
                             path(key).c_str(), what);
    }

    std::string path(const char* key) const { return where_.empty() ? key : where_ + "." + key; }
    const std::string& file() const { return file_; }

private:
    const std::string& file_;
    const Json& object_;
    std::string where_;
};

bool oneOf(const std::string& value, std::initializer_list<const char*> allowed) {
    for (const char* a : allowed) {
        if (value == a) return true;
    }
    return false;
}

// ---------------------------------------------------------------------------------------------
// Manifest

Status readFrame(const Fields& f, ReplayFrameEntry& out) {
    PICKLINE_TRY(f.integer("index", out.index, 0, INT32_MAX));
    PICKLINE_TRY(f.integer("t_us", out.t_us));
    if (out.t_us < 0) return f.fail("t_us", "must not be negative");
    PICKLINE_TRY(f.string("colour", out.colour));
    PICKLINE_TRY(f.string("depth", out.depth));
    // Truth is optional, but a key that is there must be a path.
    if (f.has("labels")) PICKLINE_TRY(f.string("labels", out.labels));
    if (f.has("instances")) PICKLINE_TRY(f.string("instances", out.instances));
    if (f.has("truth")) PICKLINE_TRY(f.string("truth", out.truth));
    return {};
}

// Rules shared by the reader and the writer, on the parsed struct.
Status checkManifest(const std::string& file, const ReplayManifest& m) {
    if (!oneOf(m.crop, {"litchi", "guava", "citrus"})) {
        return PICKLINE_FAIL(ErrorCode::kFormat,
                             "%s: key \"crop\" is \"%s\"; expected litchi, guava or citrus",
                             file.c_str(), m.crop.c_str());
    }
    if (!oneOf(m.view, {"canopy", "far", "close"})) {
        return PICKLINE_FAIL(ErrorCode::kFormat,
                             "%s: key \"view\" is \"%s\"; expected canopy, far or close",
                             file.c_str(), m.view.c_str());
    }
    if (m.sensor.empty() || m.calibration.empty()) {
        return PICKLINE_FAIL(ErrorCode::kFormat, "%s: keys \"sensor\" and \"calibration\" must not be empty",
                             file.c_str());
    }
    if (m.frames.empty()) {
        return PICKLINE_FAIL(ErrorCode::kFormat, "%s: key \"frames\" holds no frames", file.c_str());
    }
    std::set<int> indices;
    for (std::size_t i = 0; i < m.frames.size(); ++i) {
        const ReplayFrameEntry& e = m.frames[i];
        if (e.index < 0 || e.t_us < 0) {
            return PICKLINE_FAIL(ErrorCode::kFormat, "%s: frames[%zu]: index %d and t_us %lld must not be negative",
                                 file.c_str(), i, e.index, static_cast<long long>(e.t_us));
        }
        if (e.colour.empty() || e.depth.empty()) {
            return PICKLINE_FAIL(ErrorCode::kFormat, "%s: frames[%zu]: colour and depth paths are required",
                                 file.c_str(), i);
        }
        if (!indices.insert(e.index).second) {
            return PICKLINE_FAIL(ErrorCode::kFormat, "%s: frames[%zu]: index %d appears twice",
                                 file.c_str(), i, e.index);
        }
        if (i > 0 && e.t_us <= m.frames[i - 1].t_us) {
            return PICKLINE_FAIL(ErrorCode::kFormat,
                                 "%s: frames[%zu]: t_us %lld does not increase (previous frame %lld)",
                                 file.c_str(), i, static_cast<long long>(e.t_us),
                                 static_cast<long long>(m.frames[i - 1].t_us));
        }
    }
    return {};
}

Expected<ReplayManifest> parseManifest(const std::string& file, const Json& j) {
    const Fields top(file, j, "");
    ReplayManifest m;
    std::string format;
    auto formatKey = top.get("format", &Json::is_string, "a string");
    if (!formatKey) return std::unexpected(formatKey.error());
    format = (*formatKey)->get<std::string>();
    if (format != kFormatName) {
        return PICKLINE_FAIL(ErrorCode::kFormat, "%s: key \"format\" is \"%s\", not \"%s\"",
                             file.c_str(), format.c_str(), kFormatName);
    }
    std::int64_t version = 0;
    PICKLINE_TRY(top.integer("version", version));
    if (version > kReplayFormatVersion) {
        return PICKLINE_FAIL(ErrorCode::kFormat,
                             "%s: replay format version %lld is newer than this pickline (%d)",
                             file.c_str(), static_cast<long long>(version), kReplayFormatVersion);
    }
    if (version < 1) {
        return PICKLINE_FAIL(ErrorCode::kFormat, "%s: replay format version %lld is not valid",
                             file.c_str(), static_cast<long long>(version));
    }
    m.version = static_cast<int>(version);
    PICKLINE_TRY(top.string("crop", m.crop));
    PICKLINE_TRY(top.string("sensor", m.sensor));
    PICKLINE_TRY(top.string("view", m.view));
    auto generator = top.get("generator", &Json::is_string, "a string");
    if (!generator) return std::unexpected(generator.error());
    m.generator = (*generator)->get<std::string>();  // free text, may be empty
    PICKLINE_TRY(top.string("calibration", m.calibration));
    auto frames = top.get("frames", &Json::is_array, "an array");
    if (!frames) return std::unexpected(frames.error());
    m.frames.resize((*frames)->size());
    for (std::size_t i = 0; i < m.frames.size(); ++i) {
        const Json& fj = (**frames)[i];
        const std::string where = "frames[" + std::to_string(i) + "]";
        if (!fj.is_object()) {
            return PICKLINE_FAIL(ErrorCode::kFormat, "%s: key \"%s\" must be an object, got %s",
                                 file.c_str(), where.c_str(), fj.type_name());
        }
        PICKLINE_TRY(readFrame(Fields(file, fj, where), m.frames[i]));
    }
    PICKLINE_TRY(checkManifest(file, m));
    return m;
}

// ---------------------------------------------------------------------------------------------
// Calibration

Status readIntrinsics(const Fields& f, CameraModel& out, bool depth) {
    Intrinsics& k = out.intrinsics;
    PICKLINE_TRY(f.integer("width", k.width, 1, 16384));
    PICKLINE_TRY(f.integer("height", k.height, 1, 16384));
    PICKLINE_TRY(f.number("fx", k.fx));
    PICKLINE_TRY(f.number("fy", k.fy));
    PICKLINE_TRY(f.number("cx", k.cx));
    PICKLINE_TRY(f.number("cy", k.cy));
    PICKLINE_TRY(f.numbers("distortion", k.distortion.data(), k.distortion.size()));
    if (depth) {
        PICKLINE_TRY(f.number("depth_unit_mm", out.depthUnit_mm));
    }
    return {};
}

// Calibration checks shared by reader and writer.
Status checkCalibration(const std::string& file, const Calibration& c) {
    const std::string colourWhat = file + ": colour";
    const std::string depthWhat = file + ": depth";
    const std::string transformWhat = file + ": depth_to_colour";
    PICKLINE_TRY(c.colour.validate(colourWhat.c_str()));
    PICKLINE_TRY(c.depth.validate(depthWhat.c_str()));
    // Files carry rotations printed to a few decimals; 1e-5 accepts those, rejects real errors.
    PICKLINE_TRY(c.colourFromDepth.validate(transformWhat.c_str(), 1e-5));
    return {};
}

Expected<Calibration> parseCalibration(const std::string& file, const Json& j) {
    const Fields top(file, j, "");
    Calibration c;
    auto colour = top.object("colour");
    if (!colour) return std::unexpected(colour.error());
    PICKLINE_TRY(readIntrinsics(*colour, c.colour, false));
    auto depth = top.object("depth");
    if (!depth) return std::unexpected(depth.error());
    PICKLINE_TRY(readIntrinsics(*depth, c.depth, true));
    auto extrinsics = top.object("depth_to_colour");
    if (!extrinsics) return std::unexpected(extrinsics.error());
    double r[9] = {};
    double t[3] = {};
    PICKLINE_TRY(extrinsics->numbers("rotation", r, 9));
    PICKLINE_TRY(extrinsics->numbers("translation_mm", t, 3));
    for (int row = 0; row < 3; ++row) {
        for (int col = 0; col < 3; ++col) {
            c.colourFromDepth.rotation(row, col) = r[row * 3 + col];
        }
        c.colourFromDepth.translation_mm(row) = t[row];
    }
    PICKLINE_TRY(checkCalibration(file, c));
    return c;
}

Json intrinsicsJson(const CameraModel& m, bool depth) {
    const Intrinsics& k = m.intrinsics;
    Json j;
    j["width"] = k.width;
    j["height"] = k.height;
    j["fx"] = k.fx;
    j["fy"] = k.fy;
    j["cx"] = k.cx;
    j["cy"] = k.cy;
    j["distortion"] = Json::array();
    for (double d : k.distortion) j["distortion"].push_back(d);
    if (depth) j["depth_unit_mm"] = m.depthUnit_mm;
    return j;
}

std::string dump(const Json& j) {
    // Invalid UTF-8 in a free-text field is replaced rather than thrown about.
    return j.dump(2, ' ', false, Json::error_handler_t::replace) + "\n";
}

std::string joinPath(const std::string& dir, const std::string& name) {
    if (dir.empty()) return name;
    if (!name.empty() && name.front() == '/') return name;
    return dir.back() == '/' ? dir + name : dir + "/" + name;
}

}  // namespace

Expected<ReplayManifest> readManifest(const std::string& dir) {
    const std::string file = joinPath(dir, "manifest.json");
    try {
        auto j = parseFile(file);
        if (!j) return std::unexpected(j.error());
        return parseManifest(file, *j);
    } catch (const std::exception& e) {
        // Only allocation failure can land here: every access above is type-checked first.
        return PICKLINE_FAIL(ErrorCode::kInternal, "%s: %s", file.c_str(), e.what());
    }
}

Expected<Calibration> readCalibration(const std::string& path) {
    try {
        auto j = parseFile(path);
        if (!j) return std::unexpected(j.error());
        return parseCalibration(path, *j);
    } catch (const std::exception& e) {
        return PICKLINE_FAIL(ErrorCode::kInternal, "%s: %s", path.c_str(), e.what());
    }
}

Status writeManifest(const std::string& dir, const ReplayManifest& manifest) {
    const std::string file = joinPath(dir, "manifest.json");
    try {
        PICKLINE_TRY(checkManifest(file, manifest));
        Json j;
        j["format"] = kFormatName;
        j["version"] = kReplayFormatVersion;
        j["crop"] = manifest.crop;
        j["sensor"] = manifest.sensor;
        j["view"] = manifest.view;
        j["generator"] = manifest.generator;
        j["calibration"] = manifest.calibration;
        j["frames"] = Json::array();
        for (const ReplayFrameEntry& e : manifest.frames) {
            Json f;
            f["index"] = e.index;
            f["t_us"] = e.t_us;
            f["colour"] = e.colour;
            f["depth"] = e.depth;
            if (!e.labels.empty()) f["labels"] = e.labels;
            if (!e.instances.empty()) f["instances"] = e.instances;
            if (!e.truth.empty()) f["truth"] = e.truth;
            j["frames"].push_back(std::move(f));
        }
        return writeText(file, dump(j));
    } catch (const std::exception& e) {
        return PICKLINE_FAIL(ErrorCode::kInternal, "%s: %s", file.c_str(), e.what());
    }
}

Status writeCalibration(const std::string& path, const Calibration& calibration) {
    try {
        PICKLINE_TRY(checkCalibration(path, calibration));
        Json j;
        j["colour"] = intrinsicsJson(calibration.colour, false);
        j["depth"] = intrinsicsJson(calibration.depth, true);
        Json extrinsics;
        extrinsics["rotation"] = Json::array();
        for (int row = 0; row < 3; ++row) {
            for (int col = 0; col < 3; ++col) {
                extrinsics["rotation"].push_back(calibration.colourFromDepth.rotation(row, col));
            }
        }
        extrinsics["translation_mm"] = Json::array();
        for (int i = 0; i < 3; ++i) {
            extrinsics["translation_mm"].push_back(calibration.colourFromDepth.translation_mm(i));
        }
        j["depth_to_colour"] = std::move(extrinsics);
        return writeText(path, dump(j));
    } catch (const std::exception& e) {
        return PICKLINE_FAIL(ErrorCode::kInternal, "%s: %s", path.c_str(), e.what());
    }
}

}  // namespace pickline
