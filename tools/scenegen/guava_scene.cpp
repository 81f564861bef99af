// Guava tree (guava paper Sec. 2.1 and 2.2.4): green-yellow fruits of 30-45 mm radius hanging on
// short stalks below their mother branches, among leaves; the pose of each fruit is the unit vector
// from the nearest mother-branch point to its centre.
#include "tools/scenegen/scene_builder.hpp"

namespace pickline::scenegen {

namespace {

constexpr double kStalkRadius_mm = 2.0;

void addMotherBranch(SceneBuilder& b, int barkMaterial) {
    const SceneParams& p = b.params();
    // Mother branches run roughly sideways, rising or falling, seldom along the view axis; the
    // middle of each is in view, where its fruits hang.
    const Vec3 middle = b.randomPointInView(0.25, Range{p.distance_mm.lo, p.distance_mm.hi});
    const Vec3 direction = normalised(Vec3{b.random().below(2) == 0 ? 1.0 : -1.0, b.random().uniform(-0.7, 0.7),
                                           b.random().uniform(-0.5, 0.5)});
    const double length = drawIn(b.random(), p.twigLength_mm);
    const Vec3 start = middle - direction * (0.5 * length) - Vec3{0.0, 60.0, 0.0};  // fruit hangs below
    std::vector<Vec3> line = b.wanderingCurve(start, direction, length, p.twigCurl, Vec3{}, 8.0);
    const double r = drawIn(b.random(), p.twigRadius_mm);
    const int id = b.addBranch(std::move(line), r, r * 0.75, true, barkMaterial);

    const int fruits = drawIn(b.random(), p.fruitsPerCluster);
    const std::vector<Vec3> c = b.object(id).centreline;
    for (int f = 0, attempt = 0; f < fruits && attempt < 30; ++attempt) {
        // Along the middle 70% of the branch.
        const std::size_t i = c.size() * 15 / 100 + b.random().below(static_cast<std::uint32_t>(c.size() * 70 / 100));
        const double radius = drawIn(b.random(), p.fruitRadius_mm);
        const double stalk = b.random().uniform(8.0, 25.0);
        // Below the branch, swinging a little sideways and in depth.
        const Vec3 hang = normalised(Vec3{b.random().uniform(-0.5, 0.5), 1.0, b.random().uniform(-0.6, 0.6)});
        const Vec3 attach = c[i] + Vec3{0.0, r * 0.8, 0.0};
        const Vec3 centre = attach + hang * (stalk + radius);
        if (b.overlapsFruit(centre, radius, 0.0)) continue;
        if (norm(nearestOnPolyline(c, centre) - centre) < radius + r + 2.0) continue;
        b.addFruit(centre, radius, id, b.fruitMaterial());
        b.addStalk(attach, centre - hang * (radius * 0.9), kStalkRadius_mm, id, barkMaterial);
        if (f == 0) b.object(id).pickingPoint_mm = nearestOnPolyline(c, centre);
        ++f;
    }
    b.object(id).fruitBearing = !b.object(id).fruits.empty();
}

}  // namespace

void buildGuava(SceneBuilder& b) {
    const SceneParams& p = b.params();
    addMainBranches(b);
    const int barkMaterial = b.addColourMaterial(p.twigColour, 0.03, 2);
    const int branches = drawIn(b.random(), p.clusters);
    for (int i = 0; i < branches; ++i) addMotherBranch(b, barkMaterial);
    for (int i = 0; i < p.fruitlessTwigs; ++i) {
        const Vec3 start = b.randomPointInView(-0.1, Range{p.distance_mm.lo, p.distance_mm.hi + 100.0});
        const Vec3 direction = randomUnit(b.random());
        const double length = drawIn(b.random(), p.twigLength_mm) * 0.6;
        std::vector<Vec3> line = b.wanderingCurve(start, direction, length, p.twigCurl, Vec3{}, 8.0);
        const double r = drawIn(b.random(), p.twigRadius_mm) * 0.6;
        b.addBranch(std::move(line), r, r * 0.6, false, barkMaterial);
    }
    b.scatterLeaves(p.leaves);
}

}  // namespace pickline::scenegen
