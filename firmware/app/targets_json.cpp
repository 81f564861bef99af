#include "firmware/app/targets_json.hpp"

namespace pickline {

namespace {

constexpr int kMmDecimals = 3;
constexpr int kUnitDecimals = 6;
constexpr int kConfidenceDecimals = 4;

void vector3(TextBuffer& out, const char* key, const Eigen::Vector3f& v, int decimals) noexcept {
    out.append("\"%s\": [", key);
    for (int i = 0; i < 3; ++i) {
        if (i > 0) out.append(", ");
        out.appendJsonNumber(static_cast<double>(v[i]), decimals);
    }
    out.append("]");
}

void number(TextBuffer& out, const char* key, float v, int decimals) noexcept {
    out.append("\"%s\": ", key);
    out.appendJsonNumber(static_cast<double>(v), decimals);
}

void lines(TextBuffer& out, const TargetList<PickingLine>& list) noexcept {
    out.append(", \"lines\": [");
    for (std::size_t i = 0; i < list.size(); ++i) {
        const PickingLine& l = list[i];
        out.append("%s{\"id\": %d, ", i == 0 ? "" : ", ", l.clusterId);
        vector3(out, "p0_mm", l.p0_mm, kMmDecimals);
        out.append(", ");
        vector3(out, "p1_mm", l.p1_mm, kMmDecimals);
        out.append(", ");
        vector3(out, "picking_point_mm", l.pickingPoint_mm, kMmDecimals);
        out.append(", ");
        vector3(out, "direction", l.direction, kUnitDecimals);
        out.append(", ");
        number(out, "confidence", l.confidence, kConfidenceDecimals);
        out.append(", \"support\": %u}", l.support);
    }
    out.append("]");
}

void fruits(TextBuffer& out, const TargetList<FruitPose>& list) noexcept {
    out.append(", \"fruits\": [");
    for (std::size_t i = 0; i < list.size(); ++i) {
        const FruitPose& f = list[i];
        out.append("%s{\"id\": %d, ", i == 0 ? "" : ", ", f.id);
        vector3(out, "centre_mm", f.centre_mm, kMmDecimals);
        out.append(", ");
        number(out, "radius_mm", f.radius_mm, kMmDecimals);
        out.append(", ");
        vector3(out, "pose", f.approach, kUnitDecimals);
        out.append(", \"branch\": %d, ", f.branchId);
        number(out, "confidence", f.confidence, kConfidenceDecimals);
        out.append("}");
    }
    out.append("]");
}

void bunches(TextBuffer& out, const TargetList<BunchTarget>& list) noexcept {
    out.append(", \"bunches\": [");
    for (std::size_t i = 0; i < list.size(); ++i) {
        const BunchTarget& b = list[i];
        out.append("%s{\"id\": %d, ", i == 0 ? "" : ", ", b.id);
        vector3(out, "box_min_mm", b.boxMin_mm, kMmDecimals);
        out.append(", ");
        vector3(out, "box_max_mm", b.boxMax_mm, kMmDecimals);
        out.append(", \"fruit_count\": %u, \"order\": %d, ", b.fruitCount, b.order);
        vector3(out, "approach_mm", b.approach_mm, kMmDecimals);
        out.append("}");
    }
    out.append("]");
}

}  // namespace

bool formatTargetsLine(TextBuffer& out, const TargetsLine& line) noexcept {
    out.append("{\"frame\": %lld, \"t_us\": %lld, \"profile\": ", static_cast<long long>(line.frameId),
               static_cast<long long>(line.t_us));
    out.appendJsonString(line.profile);
    if (line.error == nullptr) {
        out.append(", \"status\": \"ok\"");
    } else {
        out.append(", \"status\": \"error\", \"error\": ");
        out.appendJsonString(line.error);
    }
    if (line.targets != nullptr) {
        // An errored frame keeps the keys, with empty lists: a reader need not special-case it.
        if (line.outputs & kTargetLines) lines(out, line.targets->lines);
        if (line.outputs & kTargetFruits) fruits(out, line.targets->fruits);
        if (line.outputs & kTargetBunches) bunches(out, line.targets->bunches);
    }
    out.append(", \"stage_us\": {");
    if (line.stages != nullptr) {
        for (int i = 0; i < line.stages->count(); ++i) {
            out.append("%s\"%s\": %lld", i == 0 ? "" : ", ", line.stages->name(i),
                       static_cast<long long>(line.stages->us(i)));
        }
    }
    out.append("}}\n");
    return !out.overflow();
}

}  // namespace pickline
