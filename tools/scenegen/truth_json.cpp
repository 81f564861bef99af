// truth.json writing (REPLAY-FORMAT.md). Numbers are rounded before they reach the JSON writer so
// files are small and stable; nlohmann_json prints the shortest text that reads back the same double.
#include <cmath>
#include <string>

#include <nlohmann/json.hpp>

#include "tools/scenegen/ground_truth.hpp"

namespace pickline::scenegen {

namespace {

double roundTo(double v, double scale) {
    const double r = std::nearbyint(v * scale) / scale;
    return r == 0.0 ? 0.0 : r;  // no "-0.0"
}

nlohmann::ordered_json point(Vec3 p) { return nlohmann::ordered_json::array({roundTo(p.x, 100.0), roundTo(p.y, 100.0), roundTo(p.z, 100.0)}); }
nlohmann::ordered_json direction(Vec3 d) {
    return nlohmann::ordered_json::array({roundTo(d.x, 1e4), roundTo(d.y, 1e4), roundTo(d.z, 1e4)});
}

nlohmann::ordered_json branchJson(const ObjectTruth& t) {
    nlohmann::ordered_json o;
    o["id"] = t.id;
    o["kind"] = "branch";
    o["fruit_bearing"] = t.fruitBearing;
    o["line"] = {{"p0_mm", point(t.line.p0_mm)}, {"p1_mm", point(t.line.p1_mm)}};
    if (t.fruitBearing) o["picking_point_mm"] = point(t.pickingPoint_mm);
    o["visible_px"] = t.visiblePx;
    o["fruits"] = t.fruits;
    return o;
}

nlohmann::ordered_json fruitJson(const ObjectTruth& t) {
    nlohmann::ordered_json o;
    o["id"] = t.id;
    o["kind"] = "fruit";
    o["centre_mm"] = point(t.centre_mm);
    o["radius_mm"] = roundTo(t.radius_mm, 100.0);
    o["branch"] = t.branch;
    o["pose"] = direction(t.pose);
    o["visible_px"] = t.visiblePx;
    return o;
}

nlohmann::ordered_json bunchJson(const ObjectTruth& t) {
    nlohmann::ordered_json o;
    o["id"] = t.id;
    o["kind"] = "bunch";
    o["box_min_mm"] = point(t.boxMin_mm);
    o["box_max_mm"] = point(t.boxMax_mm);
    o["fruits"] = t.fruits;
    o["approach_mm"] = point(t.approach_mm);
    return o;
}

nlohmann::ordered_json stemBifurcationJson(const ObjectTruth& t) {
    nlohmann::ordered_json o;
    o["id"] = t.id;
    o["kind"] = "stem_bifurcation";
    o["centre_mm"] = point(t.centre_mm);
    o["bunch"] = t.bunch;
    return o;
}

nlohmann::ordered_json objectJson(const ObjectTruth& t) {
    switch (t.kind) {
        case ObjectKind::kFruit: return fruitJson(t);
        case ObjectKind::kBunch: return bunchJson(t);
        case ObjectKind::kStemBifurcation: return stemBifurcationJson(t);
        case ObjectKind::kBranch: break;
    }
    return branchJson(t);
}

}  // namespace

std::string truthJson(const FrameTruth& truth) {
    // One object per line: small files whose diffs read well in review.
    std::string text = "{\"frame\": " + std::to_string(truth.frame) + ", \"objects\": [";
    for (std::size_t i = 0; i < truth.objects.size(); ++i) {
        const ObjectTruth& t = truth.objects[i];
        text += i == 0 ? "\n  " : ",\n  ";
        text += objectJson(t).dump();
    }
    text += "\n]}\n";
    return text;
}

}  // namespace pickline::scenegen
