// Citrus tree (citrus paper Sec. 2.1): orange fruits of 25-40 mm radius, about 600 mm in front of
// the camera, in small groups among dense leaves, some touching a neighbour. Each fruit hangs from
// its own short stalk twig.
#include <algorithm>

#include "tools/scenegen/scene_builder.hpp"

namespace pickline::scenegen {

namespace {

// A stalk twig coming down to the top of a fruit at `centre`; returns its id.
int addStalkTwig(SceneBuilder& b, Vec3 centre, double radius, int barkMaterial) {
    const SceneParams& p = b.params();
    const Vec3 top = centre + Vec3{0.0, -radius * 0.95, 0.0};
    const Vec3 up{b.random().uniform(-0.6, 0.6), -1.0, b.random().uniform(-0.4, 0.4)};
    std::vector<Vec3> line = b.wanderingCurve(top, up, drawIn(b.random(), p.twigLength_mm), p.twigCurl,
                                              Vec3{}, 4.0);
    std::reverse(line.begin(), line.end());  // top (-y) first
    const double r = drawIn(b.random(), p.twigRadius_mm);
    const int id = b.addBranch(std::move(line), r, r * 0.8, true, barkMaterial);
    b.object(id).pickingPoint_mm = b.object(id).centreline.back();
    return id;
}

void addGroup(SceneBuilder& b, int barkMaterial) {
    const SceneParams& p = b.params();
    const int count = drawIn(b.random(), p.fruitsPerCluster);
    Vec3 previous{};
    double previousRadius = 0.0;
    for (int f = 0, attempt = 0; f < count && attempt < 40; ++attempt) {
        const double radius = drawIn(b.random(), p.fruitRadius_mm);
        Vec3 centre = b.randomPointInView(0.05, p.distance_mm);
        if (f > 0) {
            // Touching: centres exactly one radius sum apart (plus a hair, so the spheres meet
            // without overlapping); otherwise a small gap.
            const bool touching = b.random().uniform() < p.touchingShare;
            const Vec3 dir = normalised(Vec3{b.random().uniform(-1.0, 1.0), b.random().uniform(-0.6, 0.6),
                                             b.random().uniform(-0.5, 0.5)});
            const double gap = touching ? 0.05 : b.random().uniform(10.0, 60.0);
            centre = previous + dir * (previousRadius + radius + gap);
        }
        if (b.overlapsFruit(centre, radius, -0.001)) continue;
        const int twig = addStalkTwig(b, centre, radius, barkMaterial);
        b.addFruit(centre, radius, twig, b.fruitMaterial());
        previous = centre;
        previousRadius = radius;
        ++f;
    }
}

}  // namespace

void buildCitrus(SceneBuilder& b) {
    const SceneParams& p = b.params();
    addMainBranches(b);
    const int barkMaterial = b.addColourMaterial(p.twigColour, 0.03, 2);
    const int groups = drawIn(b.random(), p.clusters);
    for (int i = 0; i < groups; ++i) addGroup(b, barkMaterial);
    for (int i = 0; i < p.fruitlessTwigs; ++i) {
        const Vec3 start = b.randomPointInView(-0.1, Range{p.distance_mm.lo, p.distance_mm.hi + 100.0});
        const Vec3 direction = randomUnit(b.random());
        const double length = drawIn(b.random(), p.twigLength_mm) * 2.0;
        std::vector<Vec3> line = b.wanderingCurve(start, direction, length, p.twigCurl, Vec3{}, 5.0);
        const double r = drawIn(b.random(), p.twigRadius_mm);
        b.addBranch(std::move(line), r, r * 0.6, false, barkMaterial);
    }
    b.scatterLeaves(p.leaves);
}

}  // namespace pickline::scenegen
