#include "tools/scenegen/ground_truth.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace pickline::scenegen {

std::vector<Vec3> resampleCentreline(const std::vector<Vec3>& centreline) {
    std::vector<Vec3> out;
    if (centreline.empty()) return out;
    out.push_back(centreline.front());
    for (std::size_t i = 0; i + 1 < centreline.size(); ++i) {
        const Vec3 a = centreline[i];
        const Vec3 b = centreline[i + 1];
        const int steps = std::max(1, static_cast<int>(std::ceil(norm(b - a) / kCentrelineSample_mm)));
        for (int s = 1; s <= steps; ++s) out.push_back(lerp(a, b, static_cast<double>(s) / steps));
    }
    return out;
}

namespace {

bool allCoincide(const std::vector<Vec3>& points) {
    for (const Vec3& p : points) {
        if (norm(p - points.front()) > kMinTruthLine_mm) return false;
    }
    return true;
}

}  // namespace

Line3 visibleLine(const std::vector<Vec3>& visible, const std::vector<Vec3>& samples, std::size_t firstVisible,
                  std::size_t lastVisible) {
    if (!allCoincide(visible)) return pcaLine(visible);
    // The visible samples stand for the piece of twig between their neighbours on the centreline:
    // widen that piece one sample at a time on each side until it has a length.
    std::size_t lo = firstVisible;
    std::size_t hi = lastVisible;
    while (lo > 0 || hi + 1 < samples.size()) {
        if (lo > 0) --lo;
        if (hi + 1 < samples.size()) ++hi;
        const std::vector<Vec3> piece(samples.begin() + static_cast<std::ptrdiff_t>(lo),
                                      samples.begin() + static_cast<std::ptrdiff_t>(hi) + 1);
        if (!allCoincide(piece)) return pcaLine(piece);
    }
    return pcaLine(visible);  // the whole centreline is one point
}

bool colourPixelOf(const CameraModel& colour, const Pose& colourFromDepth, Vec3 p_mm, int& u, int& v) {
    const Vec3 c = colourFromDepth.apply(p_mm);
    if (c.z <= 1.0) return false;
    const Intrinsics& k = colour.intrinsics;
    const double fu = std::floor(k.fx * c.x / c.z + k.cx + 0.5);
    const double fv = std::floor(k.fy * c.y / c.z + k.cy + 0.5);
    if (fu < 0.0 || fv < 0.0 || fu >= k.width || fv >= k.height) return false;
    u = static_cast<int>(fu);
    v = static_cast<int>(fv);
    return true;
}

FrameTruth computeTruth(int frame, const Scene& scene, const CameraModel& colour, const Pose& colourFromDepth,
                        const std::vector<std::uint16_t>& objects) {
    FrameTruth truth;
    truth.frame = frame;
    std::vector<std::int64_t> pixels(scene.objects.size() + 1, 0);
    for (std::uint16_t id : objects) {
        if (id > 0 && id <= scene.objects.size()) ++pixels[id];
    }
    const int width = colour.intrinsics.width;
    for (const SceneObject& o : scene.objects) {
        ObjectTruth t;
        t.id = o.id;
        t.kind = o.kind;
        t.visiblePx = pixels[static_cast<std::size_t>(o.id)];
        if (o.kind == ObjectKind::kStemBifurcation) {
            t.centre_mm = o.centre_mm;
            t.bunch = o.bunch;
        } else if (o.kind == ObjectKind::kBunch) {
            t.fruits = o.fruits;
            t.boxMin_mm = o.boxMin_mm;
            t.boxMax_mm = o.boxMax_mm;
            t.approach_mm = o.approach_mm;
        } else if (o.kind == ObjectKind::kFruit) {
            t.centre_mm = o.centre_mm;
            t.radius_mm = o.fruitRadius_mm;
            t.branch = o.branch;
            t.pose = o.pose;
        } else {
            t.fruitBearing = o.fruitBearing;
            t.pickingPoint_mm = o.pickingPoint_mm;
            t.fruits = o.fruits;
            const std::vector<Vec3> samples = resampleCentreline(o.centreline);
            std::size_t firstVisible = samples.size();
            std::size_t lastVisible = 0;
            for (std::size_t s = 0; s < samples.size(); ++s) {
                const Vec3& p = samples[s];
                int u = 0, v = 0;
                if (!colourPixelOf(colour, colourFromDepth, p, u, v)) continue;
                const std::size_t i = static_cast<std::size_t>(v) * static_cast<std::size_t>(width) +
                                      static_cast<std::size_t>(u);
                if (objects[i] != o.id) continue;
                t.visibleCentreline.push_back(p);
                firstVisible = std::min(firstVisible, s);
                lastVisible = std::max(lastVisible, s);
            }
            // A hidden branch keeps the line of its whole centreline, so every branch has one.
            t.line = t.visibleCentreline.empty() ? pcaLine(samples)
                                                 : visibleLine(t.visibleCentreline, samples, firstVisible, lastVisible);
            if (o.pickOnVisibleStem && !samples.empty()) {
                const std::size_t top = t.visibleCentreline.empty() ? 0 : firstVisible;
                t.pickingPoint_mm = samples[(top + samples.size() - 1) / 2];
            }
        }
        truth.objects.push_back(std::move(t));
    }
    return truth;
}

}  // namespace pickline::scenegen
