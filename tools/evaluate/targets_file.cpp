#include "tools/evaluate/targets_file.hpp"

#include <set>

#include "tools/evaluate/json_fields.hpp"

namespace pickline {
namespace {

std::string itemWhere(const std::string& what, const char* list, std::size_t i) {
    return what + ": " + list + "[" + std::to_string(i) + "]";
}

Expected<PredictedLine> readLine(const JsonFields& f) {
    PICKLINE_TRY(f.requireObject());
    PredictedLine l;
    auto id = f.integer("id");
    if (!id) return std::unexpected(id.error());
    l.id = *id;
    auto p0 = f.vec3("p0_mm");
    if (!p0) return std::unexpected(p0.error());
    auto p1 = f.vec3("p1_mm");
    if (!p1) return std::unexpected(p1.error());
    l.p0_mm = *p0;
    l.p1_mm = *p1;
    auto pick = f.optionalVec3("picking_point_mm");
    if (!pick) return std::unexpected(pick.error());
    l.pickingPoint_mm = *pick;
    auto dir = f.optionalVec3("direction");
    if (!dir) return std::unexpected(dir.error());
    l.direction = *dir;
    const bool noDirection = !l.direction || l.direction->squaredNorm() == 0.0;
    if (l.p0_mm == l.p1_mm && noDirection) {
        return PICKLINE_FAIL(ErrorCode::kFormat,
                             "%s: p0_mm equals p1_mm and there is no direction", f.where().c_str());
    }
    auto confidence = f.optionalNumber("confidence");
    if (!confidence) return std::unexpected(confidence.error());
    l.confidence = *confidence;
    return l;
}

Expected<PredictedFruit> readFruit(const JsonFields& f) {
    PICKLINE_TRY(f.requireObject());
    PredictedFruit fr;
    auto id = f.integer("id");
    if (!id) return std::unexpected(id.error());
    fr.id = *id;
    auto centre = f.vec3("centre_mm");
    if (!centre) return std::unexpected(centre.error());
    fr.centre_mm = *centre;
    auto radius = f.optionalNumber("radius_mm");
    if (!radius) return std::unexpected(radius.error());
    if (*radius && !(**radius >= 0.0)) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange, "%s: negative",
                             f.child("radius_mm").c_str());
    }
    fr.radius_mm = *radius;
    auto pose = f.optionalVec3("pose");
    if (!pose) return std::unexpected(pose.error());
    if (*pose && (*pose)->squaredNorm() == 0.0) {
        return PICKLINE_FAIL(ErrorCode::kFormat, "%s: zero vector", f.child("pose").c_str());
    }
    fr.pose = *pose;
    auto branch = f.optionalInteger("branch");
    if (!branch) return std::unexpected(branch.error());
    fr.branch = *branch;
    auto confidence = f.optionalNumber("confidence");
    if (!confidence) return std::unexpected(confidence.error());
    fr.confidence = *confidence;
    return fr;
}

Expected<PredictedBunch> readBunch(const JsonFields& f) {
    PICKLINE_TRY(f.requireObject());
    PredictedBunch b;
    auto id = f.integer("id");
    if (!id) return std::unexpected(id.error());
    b.id = *id;
    auto lo = f.vec3("box_min_mm");
    if (!lo) return std::unexpected(lo.error());
    auto hi = f.vec3("box_max_mm");
    if (!hi) return std::unexpected(hi.error());
    b.boxMin_mm = *lo;
    b.boxMax_mm = *hi;
    auto count = f.optionalInteger("fruit_count");
    if (!count) return std::unexpected(count.error());
    b.fruitCount = *count;
    auto order = f.optionalInteger("order");
    if (!order) return std::unexpected(order.error());
    b.order = *order;
    auto approach = f.optionalVec3("approach_mm");
    if (!approach) return std::unexpected(approach.error());
    b.approach_mm = *approach;
    return b;
}

template <typename Item, typename Reader>
Status readList(const JsonFields& top, const std::string& what, const char* key, Reader reader,
                std::vector<Item>& out) {
    auto list = top.optionalArray(key);
    if (!list) return std::unexpected(list.error());
    if (*list == nullptr) return {};
    std::size_t i = 0;
    for (const nlohmann::json& item : **list) {
        auto parsed = reader(JsonFields(item, itemWhere(what, key, i)));
        if (!parsed) return std::unexpected(parsed.error());
        out.push_back(std::move(*parsed));
        ++i;
    }
    return {};
}

Status readStages(const JsonFields& top, TargetsFrame& out) {
    if (!top.has("stage_us")) return {};
    auto stages = top.objectMember("stage_us");
    if (!stages) return std::unexpected(stages.error());
    const JsonFields sf(**stages, top.child("stage_us"));
    for (auto it = (*stages)->begin(); it != (*stages)->end(); ++it) {
        auto us = sf.number(it.key().c_str());
        if (!us) return std::unexpected(us.error());
        if (*us < 0.0) {
            return PICKLINE_FAIL(ErrorCode::kOutOfRange, "%s: negative",
                                 sf.child(it.key().c_str()).c_str());
        }
        out.stage_us.emplace_back(it.key(), *us);
    }
    return {};
}

Status readStatus(const JsonFields& top, TargetsFrame& out) {
    auto status = top.string("status");
    if (!status) return std::unexpected(status.error());
    if (*status == "ok") {
        out.ok = true;
        return {};
    }
    if (*status != "error") {
        return PICKLINE_FAIL(ErrorCode::kFormat, "%s: \"%s\" is neither \"ok\" nor \"error\"",
                             top.child("status").c_str(), status->c_str());
    }
    out.ok = false;
    auto message = top.string("error");
    if (!message) return std::unexpected(message.error());
    out.error = *message;
    return {};
}

}  // namespace

Expected<TargetsFrame> parseTargetsLine(const std::string& text, const std::string& what) {
    auto json = parseJsonText(text, what);
    if (!json) return std::unexpected(json.error());
    const JsonFields top(*json, what);
    PICKLINE_TRY(top.requireObject());
    TargetsFrame out;
    auto frame = top.integer("frame");
    if (!frame) return std::unexpected(frame.error());
    out.frame = *frame;
    auto t = top.integer("t_us");
    if (!t) return std::unexpected(t.error());
    out.t_us = *t;
    if (top.has("profile")) {
        auto profile = top.string("profile");
        if (!profile) return std::unexpected(profile.error());
        out.profile = *profile;
    }
    PICKLINE_TRY(readStatus(top, out));
    PICKLINE_TRY(readList(top, what, "lines", readLine, out.lines));
    PICKLINE_TRY(readList(top, what, "fruits", readFruit, out.fruits));
    PICKLINE_TRY(readList(top, what, "bunches", readBunch, out.bunches));
    PICKLINE_TRY(readStages(top, out));
    return out;
}

Expected<std::vector<TargetsFrame>> parseTargetsText(const std::string& text,
                                                     const std::string& fileName) {
    std::vector<TargetsFrame> frames;
    std::set<std::int64_t> seen;
    std::size_t start = 0;
    int lineNumber = 0;
    while (start < text.size()) {
        std::size_t end = text.find('\n', start);
        if (end == std::string::npos) end = text.size();
        ++lineNumber;
        const std::string line = text.substr(start, end - start);
        start = end + 1;
        if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
        const std::string what = fileName + ":" + std::to_string(lineNumber);
        auto frame = parseTargetsLine(line, what);
        if (!frame) return std::unexpected(frame.error());
        if (!seen.insert(frame->frame).second) {
            return PICKLINE_FAIL(ErrorCode::kFormat, "%s: frame %lld appears on an earlier line too",
                                 what.c_str(), static_cast<long long>(frame->frame));
        }
        frame->lineNumber = lineNumber;
        frames.push_back(std::move(*frame));
    }
    return frames;
}

Expected<std::vector<TargetsFrame>> readTargetsFile(const std::string& path) {
    auto text = readTextFile(path);
    if (!text) return std::unexpected(text.error());
    return parseTargetsText(*text, path);
}

}  // namespace pickline
