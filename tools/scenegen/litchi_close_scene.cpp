// The litchi close shot (litchi long/close paper Sec. 2.5 and 3.3.3): the camera 100 mm in front of
// one bunch's smallest enclosing box, level with its top surface, so that the fruit-bearing stem
// runs through the upper part of the frame and the top fruits fill the lower part. Each bunch hangs
// from its fruit-bearing stem, which splits at the main fork into bifurcate stems; those split again
// into stalks; each stalk's tip carries a fruit on a short pedicel, and each stem that forks one
// more part way along. Parts of up to two
// neighbouring bunches show at the sides; leaves and fruitless twigs lie behind.
//
// A bunch is grown in its own frame with the main fork at the origin (y down), then moved to its
// place: the main bunch so that the camera sits where the survey sends it (close_viewpoint.hpp),
// missed by the configured aim error; neighbours beside it with a gap.
#include <algorithm>
#include <cstddef>
#include <utility>
#include <vector>

#include "tools/scenegen/scene_builder.hpp"

namespace pickline::scenegen {

namespace {

constexpr int kMaxForkLevels = 3;           // the main fork and two more levels of stalks
constexpr double kPedicelRadius_mm = 0.7;   // litchi pedicels are about 1.5 mm thick
constexpr double kStemStep_mm = 2.0;        // centreline sample spacing of the stems
constexpr double kMinStalkRadius_mm = 0.6;
// Length of a stem piece by level (1 = bifurcate stems from the main fork), mm.
constexpr Range kPieceLength_mm[kMaxForkLevels] = {{16.0, 32.0}, {12.0, 24.0}, {10.0, 18.0}};
// The labelled fork quadrilateral (close_labels.hpp) reaches this far down each daughter: 2.5
// parent radii, at least 4 mm; up the parent it reaches twice as far (area 1:2, paper Sec. 3.3.1).
constexpr double kForkDaughterReach_mm = 4.0;
constexpr double kForkReachPerRadius = 2.5;

struct StemPiece {
    std::vector<Vec3> line;  // from its junction downwards
    double radius_mm = 0.0;
    int level = 1;
    int parent = -1;         // index of the piece it grows from; -1: the fruit-bearing stem
    bool split = false;      // ends in a fork
    bool carries = false;    // a fruit hangs from it part way along (stems that fork)
    bool bare = false;       // leads to no fruit: left out of the scene
};

struct ForkShape {
    int parent = -1;            // piece index, -1: the fruit-bearing stem
    std::vector<int> daughters;
};

struct FruitShape {
    Vec3 centre;
    double radius_mm = 0.0;
    Vec3 attach;  // the stalk tip its pedicel starts from
};

// One bunch in its own frame: main fork at the origin, y down.
struct BunchShape {
    std::vector<Vec3> stem;  // fruit-bearing stem, top first, ending at the main fork
    double stemRadius_mm = 0.0;
    std::vector<StemPiece> pieces;
    std::vector<ForkShape> forks;  // forks[0] is the main fork
    std::vector<FruitShape> fruits;
    Vec3 boxMin;
    Vec3 boxMax;
};

Vec3 endDirection(const std::vector<Vec3>& line) {
    return normalised(line.back() - line[line.size() - 2]);
}

// A unit vector perpendicular to `d`, at random.
Vec3 randomPerpendicular(Random& random, Vec3 d) {
    for (;;) {
        const Vec3 r = randomUnit(random);
        const Vec3 p = r - d * dot(r, d);
        if (norm(p) > 0.2) return normalised(p);
    }
}

// Directions of the daughters of a fork whose parent arrives along `down`: two opposite each other
// or three a third of a turn apart around it (turned and spread at random), each at least
// half downwards, so every lower fork lies below the one above it.
std::vector<Vec3> daughterDirections(Random& random, Vec3 down, int count) {
    // cos and sin of k/count turns, for count 2 and 3.
    constexpr double kTurns[2][3][2] = {{{1.0, 0.0}, {-1.0, 0.0}, {0.0, 0.0}},
                                        {{1.0, 0.0}, {-0.5, 0.8660254037844386}, {-0.5, -0.8660254037844386}}};
    const Vec3 first = randomPerpendicular(random, down);
    const Vec3 second = cross(down, first);
    std::vector<Vec3> out;
    for (int k = 0; k < count; ++k) {
        const double* turn = kTurns[count - 2][k];
        const Vec3 jitter = randomPerpendicular(random, down);
        const Vec3 side = normalised(first * turn[0] + second * turn[1] + jitter * 0.3);
        const double spread = random.uniform(0.4, 0.9);
        Vec3 d = normalised(down + side * spread);
        if (d.y < 0.6) d = normalised(Vec3{d.x, 0.6, d.z});
        out.push_back(d);
    }
    return out;
}

double polylineSegmentDistance(const std::vector<Vec3>& line, Vec3 p) { return norm(p - nearestOnPolyline(line, p)); }

// A fruit at `c` of radius `r` keeps clear of the other fruits, of every stem but the stalk
// carrying it, and of every junction.
bool fruitFits(const BunchShape& s, int ownPiece, Vec3 c, double r) {
    for (const FruitShape& f : s.fruits) {
        if (norm(f.centre - c) < f.radius_mm + r - 0.1 * std::min(f.radius_mm, r)) return false;
    }
    if (polylineSegmentDistance(s.stem, c) < r + s.stemRadius_mm + 0.5) return false;
    for (std::size_t i = 0; i < s.pieces.size(); ++i) {
        if (static_cast<int>(i) == ownPiece) continue;
        if (polylineSegmentDistance(s.pieces[i].line, c) < r + s.pieces[i].radius_mm + 0.5) return false;
    }
    return true;
}

void growPieces(SceneBuilder& b, BunchShape& s, int target) {
    Random& random = b.random();
    // Breadth first: split the oldest unsplit tip until there are enough tips for the fruits.
    std::vector<std::pair<Vec3, Vec3>> forkAt;  // junction and incoming direction, per fork
    forkAt.emplace_back(s.stem.back(), endDirection(s.stem));
    s.forks.push_back({-1, {}});
    int tips = 0;
    std::size_t next = 0;  // first piece not yet considered for splitting
    for (std::size_t f = 0; f < s.forks.size(); ++f) {
        const int level = s.forks[f].parent < 0 ? 1 : s.pieces[static_cast<std::size_t>(s.forks[f].parent)].level + 1;
        const int count = 2 + static_cast<int>(random.below(2));
        const double parentRadius = s.forks[f].parent < 0 ? s.stemRadius_mm
                                                          : s.pieces[static_cast<std::size_t>(s.forks[f].parent)].radius_mm;
        const std::vector<Vec3> dirs = daughterDirections(random, forkAt[f].second, count);
        for (const Vec3& d : dirs) {
            StemPiece piece;
            const double length = drawIn(random, kPieceLength_mm[level - 1]);
            piece.line = b.wanderingCurve(forkAt[f].first, d, length, 0.25, Vec3{0.0, 0.4, 0.0}, kStemStep_mm);
            piece.radius_mm = std::max(kMinStalkRadius_mm, parentRadius * 0.7);
            piece.level = level;
            piece.parent = s.forks[f].parent;
            s.forks[f].daughters.push_back(static_cast<int>(s.pieces.size()));
            s.pieces.push_back(std::move(piece));
        }
        tips += count - (f == 0 ? 0 : 1);
        // The next fork: the oldest piece that may still split.
        while (tips < target && next < s.pieces.size()) {
            StemPiece& p = s.pieces[next];
            ++next;
            if (p.level >= kMaxForkLevels) continue;
            p.split = true;
            s.forks.push_back({static_cast<int>(next - 1), {}});
            forkAt.emplace_back(p.line.back(), endDirection(p.line));
            break;
        }
    }
}

// A fruit of radius r on a pedicel from `attach`, hanging along `hang`: the pedicel lengthens and
// swings until the fruit finds room, as in a crowded bunch. False when it finds none.
bool placeFruit(SceneBuilder& b, BunchShape& s, int piece, Vec3 attach, Vec3 hang, double r) {
    for (int attempt = 0; attempt < 12; ++attempt) {
        const double pedicel = 2.0 + 3.0 * (attempt % 4);
        const Vec3 swing = attempt < 4 ? Vec3{} : randomPerpendicular(b.random(), hang) * 0.6;
        const Vec3 d = normalised(hang + swing);
        const Vec3 c = attach + d * (r + pedicel);
        if (!fruitFits(s, piece, c, r)) continue;
        s.fruits.push_back({c, r, attach});
        return true;
    }
    return false;
}

// Every stalk tip carries a fruit; stems that fork also carry one part way along, hanging outwards,
// so the top fruits reach up near the main fork as in a real bunch (and the box's top with them).
void placeFruits(SceneBuilder& b, BunchShape& s) {
    const SceneParams& p = b.params();
    const Vec3 fork = s.stem.back();
    for (std::size_t i = 0; i < s.pieces.size(); ++i) {
        const StemPiece& piece = s.pieces[i];
        const int self = static_cast<int>(i);
        const double r = drawIn(b.random(), p.fruitRadius_mm);
        if (piece.split) {
            const Vec3 mid = piece.line[piece.line.size() / 2];
            const Vec3 out = mid - fork;
            const Vec3 hang = normalised(Vec3{out.x, 0.0, out.z} + Vec3{0.0, 0.5 * norm(out), 0.0});
            s.pieces[i].carries = placeFruit(b, s, self, mid, hang, r);
            continue;
        }
        const Vec3 hang = normalised(endDirection(piece.line) + Vec3{0.0, 0.6, 0.0});
        s.pieces[i].bare = !placeFruit(b, s, self, piece.line.back(), hang, r);
    }
}

// Stalks that lead to no fruit are dropped, deepest first; a fork left with fewer than two
// daughters is no fork. The main fork stays, where the fruit-bearing stem ends.
void pruneBare(BunchShape& s) {
    for (std::size_t f = s.forks.size(); f-- > 1;) {
        ForkShape& fork = s.forks[f];
        int live = 0;
        for (int d : fork.daughters) live += s.pieces[static_cast<std::size_t>(d)].bare ? 0 : 1;
        StemPiece& parent = s.pieces[static_cast<std::size_t>(fork.parent)];
        if (live == 0 && !parent.carries) parent.bare = true;
        if (live < 2) fork.daughters.clear();
    }
    std::vector<ForkShape> kept;
    for (ForkShape& fork : s.forks) {
        if (kept.empty() || !fork.daughters.empty()) kept.push_back(std::move(fork));
    }
    s.forks = std::move(kept);
    for (ForkShape& fork : s.forks) {
        std::vector<int> live;
        for (int d : fork.daughters) {
            if (!s.pieces[static_cast<std::size_t>(d)].bare) live.push_back(d);
        }
        fork.daughters = std::move(live);
    }
}

BunchShape growBunch(SceneBuilder& b) {
    const SceneParams& p = b.params();
    Random& random = b.random();
    BunchShape s;
    const int target = drawIn(random, p.fruitsPerCluster);
    s.stemRadius_mm = drawIn(random, p.twigRadius_mm);
    const double lean = random.uniform(-0.35, 0.35);
    const double tilt = random.uniform(-0.3, 0.3);
    const Vec3 up{lean, -1.0, tilt};
    const double length = drawIn(random, p.twigLength_mm);
    s.stem = b.wanderingCurve(Vec3{}, up, length, p.twigCurl, normalised(up) * 0.2, kStemStep_mm);
    std::reverse(s.stem.begin(), s.stem.end());  // top (-y) first, ending at the main fork
    growPieces(b, s, target);
    placeFruits(b, s);
    pruneBare(s);
    s.boxMin = Vec3{1e300, 1e300, 1e300};
    s.boxMax = Vec3{-1e300, -1e300, -1e300};
    for (const FruitShape& f : s.fruits) {
        const Vec3 r{f.radius_mm, f.radius_mm, f.radius_mm};
        const Vec3 lo = f.centre - r;
        const Vec3 hi = f.centre + r;
        s.boxMin = {std::min(s.boxMin.x, lo.x), std::min(s.boxMin.y, lo.y), std::min(s.boxMin.z, lo.z)};
        s.boxMax = {std::max(s.boxMax.x, hi.x), std::max(s.boxMax.y, hi.y), std::max(s.boxMax.z, hi.z)};
    }
    if (s.fruits.empty()) s.boxMin = s.boxMax = Vec3{};
    return s;
}

std::vector<Vec3> shifted(const std::vector<Vec3>& line, Vec3 offset) {
    std::vector<Vec3> out;
    out.reserve(line.size());
    for (const Vec3& q : line) out.push_back(q + offset);
    return out;
}

// The first `reach_mm` of a polyline (whole samples, at least two).
std::vector<Vec3> prefix(const std::vector<Vec3>& line, double reach_mm) {
    std::vector<Vec3> out{line.front()};
    double along = 0.0;
    for (std::size_t i = 1; i < line.size() && (along < reach_mm || out.size() < 2); ++i) {
        along += norm(line[i] - line[i - 1]);
        out.push_back(line[i]);
    }
    return out;
}

// Capsule chain of `line` drawn as part of object `branch`.
void addTube(SceneBuilder& b, const std::vector<Vec3>& line, double radius_mm, int branch, int material) {
    for (std::size_t i = 0; i + 1 < line.size(); ++i) b.addStalk(line[i], line[i + 1], radius_mm, branch, material);
}

// Adds bunch `s` moved by `offset`: its fruit-bearing stem (a branch object, with the bifurcate
// stems, stalks and pedicels drawn as part of it), fruits, bunch and forks. Returns the bunch id.
int addBunchObjects(SceneBuilder& b, const BunchShape& s, Vec3 offset, int twigMaterial) {
    const int branch = b.addBranch(shifted(s.stem, offset), s.stemRadius_mm, s.stemRadius_mm * 0.9, true, twigMaterial);
    b.object(branch).pickOnVisibleStem = true;
    for (const StemPiece& piece : s.pieces) {
        if (!piece.bare) addTube(b, shifted(piece.line, offset), piece.radius_mm, branch, twigMaterial);
    }
    std::vector<int> fruitIds;
    for (const FruitShape& f : s.fruits) {
        const int material = b.fruitMaterial();
        const Vec3 c = f.centre + offset;
        const Vec3 attach = f.attach + offset;
        const int id = b.addFruit(c, f.radius_mm, branch, material);
        b.object(id).pose = normalised(c - attach);  // from its own stalk, not the stem above the fork
        b.addStalk(attach, c - b.object(id).pose * (f.radius_mm * 0.9), kPedicelRadius_mm, branch, twigMaterial);
        fruitIds.push_back(id);
    }
    if (fruitIds.empty()) {  // no room for any fruit: a bare stem, not a bunch
        b.object(branch).fruitBearing = false;
        b.object(branch).pickOnVisibleStem = false;
        return 0;
    }
    const int bunch = b.addBunch(branch);
    SceneObject& box = b.object(bunch);
    // Where the survey sends the camera for this bunch (close_viewpoint.hpp): level with the box's
    // top, centred on it, the standoff in front of it.
    box.approach_mm = {0.5 * (box.boxMin_mm.x + box.boxMax_mm.x), box.boxMin_mm.y,
                       box.boxMin_mm.z - kCloseShotDistance_mm};
    b.object(branch).bunch = bunch;
    for (int id : fruitIds) b.object(id).bunch = bunch;
    for (const ForkShape& f : s.forks) {
        SceneObject fork;
        fork.kind = ObjectKind::kStemBifurcation;
        fork.bunch = bunch;
        fork.branch = branch;
        const bool fromStem = f.parent < 0;
        const StemPiece* parent = fromStem ? nullptr : &s.pieces[static_cast<std::size_t>(f.parent)];
        fork.forkRadius_mm = fromStem ? s.stemRadius_mm * 0.9 : parent->radius_mm;
        const double reach = std::max(kForkDaughterReach_mm, kForkReachPerRadius * fork.forkRadius_mm);
        std::vector<Vec3> upwards = fromStem ? s.stem : parent->line;
        std::reverse(upwards.begin(), upwards.end());  // from the junction up the parent
        fork.forkParent = shifted(prefix(upwards, 2.0 * reach), offset);
        fork.centre_mm = fork.forkParent.front();
        for (int d : f.daughters) {
            fork.forkDaughters.push_back(shifted(prefix(s.pieces[static_cast<std::size_t>(d)].line, reach), offset));
        }
        b.addObject(std::move(fork));
    }
    return bunch;
}

void addBackgroundTwig(SceneBuilder& b, Range depth_mm, int twigMaterial) {
    const SceneParams& p = b.params();
    const Vec3 start = b.randomPointInView(-0.2, depth_mm);
    const Vec3 direction = randomUnit(b.random()) + Vec3{0.0, 0.5, 0.0};
    const double length = drawIn(b.random(), Range{150.0, 300.0});
    std::vector<Vec3> line = b.wanderingCurve(start, direction, length, 0.3, Vec3{}, 5.0);
    const double r = drawIn(b.random(), p.twigRadius_mm);
    b.addBranch(std::move(line), r, r * 0.6, false, twigMaterial);
}

}  // namespace

void buildLitchiClose(SceneBuilder& b) {
    const SceneParams& p = b.params();
    Random& random = b.random();
    const int twigMaterial = b.addColourMaterial(p.twigColour, 0.03, 2);
    const int bunches = drawIn(random, p.clusters);
    std::vector<BunchShape> shapes;
    for (int i = 0; i < bunches; ++i) shapes.push_back(growBunch(b));

    // The main bunch: camera at its viewpoint, missed by the aim error.
    const BunchShape& main = shapes.front();
    const double aimX = random.uniform(-p.closeAimError_mm, p.closeAimError_mm);
    const double aimY = random.uniform(-p.closeAimError_mm, p.closeAimError_mm);
    const double standoff = drawIn(random, p.distance_mm);
    const Vec3 mainOffset = Vec3{aimX, aimY, standoff} -
                            Vec3{0.5 * (main.boxMin.x + main.boxMax.x), main.boxMin.y, main.boxMin.z};
    std::vector<Vec3> offsets{mainOffset};
    // Neighbours: one on each side, a gap away, a little higher or lower and farther.
    const double firstSide = random.below(2) == 0 ? -1.0 : 1.0;
    for (std::size_t i = 1; i < shapes.size(); ++i) {
        const double side = i == 1 ? firstSide : -firstSide;
        const double gap = random.uniform(5.0, 40.0);
        const double dy = random.uniform(-25.0, 25.0);
        const double dz = random.uniform(0.0, 60.0);
        const Vec3 mainMin = main.boxMin + mainOffset;
        const Vec3 mainMax = main.boxMax + mainOffset;
        const BunchShape& n = shapes[i];
        const double x = side > 0.0 ? mainMax.x + gap - n.boxMin.x : mainMin.x - gap - n.boxMax.x;
        offsets.push_back({x, mainMin.y + dy - n.boxMin.y, mainMin.z + dz - n.boxMin.z});
    }
    for (std::size_t i = 0; i < shapes.size(); ++i) addBunchObjects(b, shapes[i], offsets[i], twigMaterial);

    // Behind the bunch: the rest of the tree.
    const double behind = main.boxMax.z + mainOffset.z;
    for (int i = 0; i < p.fruitlessTwigs; ++i) addBackgroundTwig(b, Range{behind + 60.0, behind + 400.0}, twigMaterial);
    constexpr int kShades = 4;
    int shades[kShades];
    for (int& s : shades) s = b.leafMaterial();
    for (int i = 0; i < p.leaves; ++i) {
        const Vec3 anchor = b.randomPointInView(-0.2, Range{behind + 30.0, p.backgroundDepth_mm - 50.0});
        b.addLeafNear(anchor, 1.0, shades[random.below(kShades)]);
    }
}

}  // namespace pickline::scenegen
