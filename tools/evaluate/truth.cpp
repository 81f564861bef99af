#include "tools/evaluate/truth.hpp"

#include "tools/evaluate/json_fields.hpp"

namespace pickline {
namespace {

Expected<std::vector<std::int64_t>> idList(const JsonFields& fields, const char* key) {
    std::vector<std::int64_t> ids;
    auto list = fields.optionalArray(key);
    if (!list) return std::unexpected(list.error());
    if (*list == nullptr) return ids;
    for (const nlohmann::json& item : **list) {
        if (!item.is_number_integer()) {
            return PICKLINE_FAIL(ErrorCode::kFormat, "%s: expected an array of whole numbers",
                                 fields.child(key).c_str());
        }
        ids.push_back(item.get<std::int64_t>());
    }
    return ids;
}

Expected<std::int64_t> visiblePixels(const JsonFields& fields) {
    auto px = fields.integer("visible_px");
    if (!px) return std::unexpected(px.error());
    if (*px < 0) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange, "%s: negative",
                             fields.child("visible_px").c_str());
    }
    return *px;
}

Status readBranch(const JsonFields& f, std::int64_t id, TruthFrame& out) {
    TruthBranch b;
    b.id = id;
    auto bearing = f.boolean("fruit_bearing");
    if (!bearing) return std::unexpected(bearing.error());
    b.fruitBearing = *bearing;
    auto line = f.objectMember("line");
    if (!line) return std::unexpected(line.error());
    const JsonFields lf(**line, f.child("line"));
    auto p0 = lf.vec3("p0_mm");
    if (!p0) return std::unexpected(p0.error());
    auto p1 = lf.vec3("p1_mm");
    if (!p1) return std::unexpected(p1.error());
    if (*p0 == *p1) {
        return PICKLINE_FAIL(ErrorCode::kFormat, "%s: p0_mm equals p1_mm, the line has no direction",
                             f.child("line").c_str());
    }
    b.p0_mm = *p0;
    b.p1_mm = *p1;
    auto pick = f.optionalVec3("picking_point_mm");
    if (!pick) return std::unexpected(pick.error());
    b.pickingPoint_mm = *pick;
    auto px = visiblePixels(f);
    if (!px) return std::unexpected(px.error());
    b.visible_px = *px;
    auto fruits = idList(f, "fruits");
    if (!fruits) return std::unexpected(fruits.error());
    b.fruits = std::move(*fruits);
    out.branches.push_back(std::move(b));
    return {};
}

Status readFruit(const JsonFields& f, std::int64_t id, TruthFrame& out) {
    TruthFruit fr;
    fr.id = id;
    auto centre = f.vec3("centre_mm");
    if (!centre) return std::unexpected(centre.error());
    fr.centre_mm = *centre;
    auto radius = f.number("radius_mm");
    if (!radius) return std::unexpected(radius.error());
    if (!(*radius > 0.0)) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange, "%s: %g is not positive",
                             f.child("radius_mm").c_str(), *radius);
    }
    fr.radius_mm = *radius;
    auto branch = f.optionalInteger("branch");
    if (!branch) return std::unexpected(branch.error());
    fr.branch = *branch;
    auto pose = f.optionalVec3("pose");
    if (!pose) return std::unexpected(pose.error());
    if (*pose && (*pose)->squaredNorm() == 0.0) {
        return PICKLINE_FAIL(ErrorCode::kFormat, "%s: zero vector", f.child("pose").c_str());
    }
    fr.pose = *pose;
    auto px = visiblePixels(f);
    if (!px) return std::unexpected(px.error());
    fr.visible_px = *px;
    out.fruits.push_back(std::move(fr));
    return {};
}

Status readBunch(const JsonFields& f, std::int64_t id, TruthFrame& out) {
    TruthBunch b;
    b.id = id;
    auto lo = f.vec3("box_min_mm");
    if (!lo) return std::unexpected(lo.error());
    auto hi = f.vec3("box_max_mm");
    if (!hi) return std::unexpected(hi.error());
    if ((hi->array() < lo->array()).any()) {
        return PICKLINE_FAIL(ErrorCode::kFormat, "%s: box_max_mm is below box_min_mm",
                             f.where().c_str());
    }
    b.boxMin_mm = *lo;
    b.boxMax_mm = *hi;
    auto fruits = idList(f, "fruits");
    if (!fruits) return std::unexpected(fruits.error());
    b.fruits = std::move(*fruits);
    auto approach = f.optionalVec3("approach_mm");
    if (!approach) return std::unexpected(approach.error());
    b.approach_mm = *approach;
    out.bunches.push_back(std::move(b));
    return {};
}

Status readStemBifurcation(const JsonFields& f, std::int64_t id, TruthFrame& out) {
    TruthStemBifurcation s;
    s.id = id;
    auto centre = f.vec3("centre_mm");
    if (!centre) return std::unexpected(centre.error());
    s.centre_mm = *centre;
    auto bunch = f.optionalInteger("bunch");
    if (!bunch) return std::unexpected(bunch.error());
    s.bunch = *bunch;
    out.stemBifurcations.push_back(s);
    return {};
}

Status readObject(const JsonFields& f, TruthFrame& out) {
    PICKLINE_TRY(f.requireObject());
    auto id = f.integer("id");
    if (!id) return std::unexpected(id.error());
    auto kind = f.string("kind");
    if (!kind) return std::unexpected(kind.error());
    if (*kind == "branch") return readBranch(f, *id, out);
    if (*kind == "fruit") return readFruit(f, *id, out);
    if (*kind == "bunch") return readBunch(f, *id, out);
    if (*kind == "stem_bifurcation") return readStemBifurcation(f, *id, out);
    ++out.unknownObjects;  // a later kind: not scored, not an error (the format may grow)
    return {};
}

}  // namespace

Expected<TruthFrame> parseTruth(const std::string& text, const std::string& what) {
    auto json = parseJsonText(text, what);
    if (!json) return std::unexpected(json.error());
    const JsonFields top(*json, what);
    PICKLINE_TRY(top.requireObject());
    TruthFrame out;
    auto frame = top.integer("frame");
    if (!frame) return std::unexpected(frame.error());
    out.frame = *frame;
    auto objects = top.array("objects");
    if (!objects) return std::unexpected(objects.error());
    std::size_t i = 0;
    for (const nlohmann::json& object : **objects) {
        const JsonFields f(object, what + ": objects[" + std::to_string(i) + "]");
        PICKLINE_TRY(readObject(f, out));
        ++i;
    }
    return out;
}

Expected<TruthFrame> readTruthFile(const std::string& path) {
    auto text = readTextFile(path);
    if (!text) return std::unexpected(text.error());
    return parseTruth(*text, path);
}

}  // namespace pickline
