// Litchi canopy (litchi paper Sec. II-A and III): 3-10 clusters per image, each a fruit-bearing
// branch hanging from a main branch and carrying a bunch of 5-30 red fruits at its lower end,
// among fruitless twigs and leaves that occlude.
#include <algorithm>

#include "tools/scenegen/scene_builder.hpp"

namespace pickline::scenegen {

namespace {

// Share of the fruit-bearing branch, from its top, that stays bare above the bunch.
constexpr double kBareShare = 0.6;
// Litchi fruit stalks (pedicels) are about 1.5 mm thick.
constexpr double kStalkRadius_mm = 0.7;

// The bunch hangs at `end`; the twig climbs from there towards the nearest main branch when one
// passes within reach above, else it leans up freely (its origin out of the picture).
std::vector<Vec3> fruitBearingLine(SceneBuilder& b, const std::vector<int>& mains, Vec3 end, double length) {
    const SceneParams& p = b.params();
    Vec3 up{b.random().uniform(-0.6, 0.6), -1.0, b.random().uniform(-0.3, 0.3)};
    double bestD = length * 1.1;
    for (int id : mains) {
        const SceneObject& m = b.object(id);
        for (const Vec3& c : m.centreline) {
            const double d = norm(c - end);
            if (c.y < end.y - 0.5 * length && d < bestD) {
                bestD = d;
                up = c - end;
            }
        }
    }
    const double climb = bestD < length * 1.1 ? bestD : length;
    std::vector<Vec3> line = b.wanderingCurve(end, up, climb, p.twigCurl, normalised(up) * 0.2, 5.0);
    std::reverse(line.begin(), line.end());  // top (-y) first
    return line;
}

void addBunch(SceneBuilder& b, int branch, int twigMaterial) {
    const SceneParams& p = b.params();
    const std::vector<Vec3> line = b.object(branch).centreline;
    const int count = drawIn(b.random(), p.fruitsPerCluster);
    const double rMean = 0.5 * (p.fruitRadius_mm.lo + p.fruitRadius_mm.hi);
    const double bunch_mm = rMean * (0.9 + 0.5 * std::sqrt(static_cast<double>(count)));
    const Vec3 centre = line.back() + Vec3{0.0, 0.4 * bunch_mm, 0.0};
    const std::size_t firstAttach = static_cast<std::size_t>(static_cast<double>(line.size()) * kBareShare);
    const std::vector<Vec3> lower(line.begin() + static_cast<std::ptrdiff_t>(firstAttach), line.end());
    int placed = 0;
    for (int attempt = 0; attempt < count * 40 && placed < count; ++attempt) {
        const double r = drawIn(b.random(), p.fruitRadius_mm);
        const Vec3 offset{b.random().uniform(-1.0, 1.0) * bunch_mm, b.random().uniform(-0.8, 1.2) * bunch_mm,
                          b.random().uniform(-1.0, 1.0) * bunch_mm};
        const Vec3 c = centre + offset;
        if (dot(offset, offset) > 1.2 * bunch_mm * bunch_mm) continue;
        if (b.overlapsFruit(c, r, 0.15)) continue;
        const Vec3 attach = nearestOnPolyline(lower, c);
        if (norm(c - attach) < r + 3.0) continue;  // the twig must not run through a fruit
        const int material = b.fruitMaterial();
        b.addFruit(c, r, branch, material);
        // Stalk from the twig to the fruit's surface.
        const Vec3 toFruit = normalised(c - attach);
        b.addStalk(attach, c - toFruit * (r * 0.9), kStalkRadius_mm, branch, twigMaterial);
        ++placed;
    }
}

void addFruitBearingBranch(SceneBuilder& b, const std::vector<int>& mains, int twigMaterial) {
    const SceneParams& p = b.params();
    // The bunch somewhere in view, its upper part clear of the image's top edge.
    const double u = b.random().uniform(-0.85, 0.85);
    const double v = b.random().uniform(-0.45, 0.75);
    const Vec3 end = b.pointInView(u, v, drawIn(b.random(), p.distance_mm));
    std::vector<Vec3> line = fruitBearingLine(b, mains, end, drawIn(b.random(), p.twigLength_mm));
    const double r = drawIn(b.random(), p.twigRadius_mm);
    const int id = b.addBranch(std::move(line), r, r * 0.7, true, twigMaterial);
    // Picking point: on the bare twig above the bunch, half way down the bare part.
    const std::vector<Vec3>& c = b.object(id).centreline;
    const std::size_t pick = static_cast<std::size_t>(static_cast<double>(c.size()) * kBareShare * 0.5);
    b.object(id).pickingPoint_mm = c[pick];
    addBunch(b, id, twigMaterial);
    if (p.view == View::kFar && !b.object(id).fruits.empty()) b.addBunch(id);
}

void addFruitlessTwig(SceneBuilder& b, int twigMaterial) {
    const SceneParams& p = b.params();
    const Vec3 start = b.randomPointInView(-0.1, Range{p.distance_mm.lo - 50.0, p.distance_mm.hi + 100.0});
    const Vec3 direction = randomUnit(b.random()) + Vec3{0.0, 0.5, 0.0};
    const double length = drawIn(b.random(), p.twigLength_mm) * 1.2;
    std::vector<Vec3> line = b.wanderingCurve(start, direction, length, p.twigCurl, Vec3{}, 5.0);
    const double r = drawIn(b.random(), p.twigRadius_mm);
    b.addBranch(std::move(line), r, r * 0.6, false, twigMaterial);
}

}  // namespace

void buildLitchi(SceneBuilder& b) {
    const SceneParams& p = b.params();
    const std::vector<int> mains = addMainBranches(b);
    const int twigMaterial = b.addColourMaterial(p.twigColour, 0.03, 2);
    const int clusters = drawIn(b.random(), p.clusters);
    for (int i = 0; i < clusters; ++i) addFruitBearingBranch(b, mains, twigMaterial);
    for (int i = 0; i < p.fruitlessTwigs; ++i) addFruitlessTwig(b, twigMaterial);
    b.scatterLeaves(p.leaves);
}

}  // namespace pickline::scenegen
