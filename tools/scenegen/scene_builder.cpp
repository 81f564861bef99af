#include "tools/scenegen/scene_builder.hpp"

#include <algorithm>

namespace pickline::scenegen {

Vec3 randomUnit(Random& random) {
    for (;;) {
        const Vec3 v{random.uniform(-1.0, 1.0), random.uniform(-1.0, 1.0), random.uniform(-1.0, 1.0)};
        const double n2 = dot(v, v);
        if (n2 > 0.01 && n2 <= 1.0) return normalised(v);
    }
}

double drawIn(Random& random, Range range) { return random.uniform(range.lo, range.hi); }

int drawIn(Random& random, CountRange range) {
    const auto span = static_cast<std::uint32_t>(range.hi - range.lo + 1);
    return range.lo + static_cast<int>(random.below(span));
}

Vec3 nearestOnPolyline(const std::vector<Vec3>& polyline, Vec3 p) {
    if (polyline.size() == 1) return polyline.front();
    Vec3 best = polyline.empty() ? p : polyline.front();
    double bestD2 = 1e300;
    for (std::size_t i = 0; i + 1 < polyline.size(); ++i) {
        const Vec3 a = polyline[i];
        const Vec3 ab = polyline[i + 1] - a;
        const double len2 = dot(ab, ab);
        const double t = len2 > 0.0 ? std::clamp(dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
        const Vec3 q = a + ab * t;
        const double d2 = dot(p - q, p - q);
        if (d2 < bestD2) {
            bestD2 = d2;
            best = q;
        }
    }
    return best;
}

Vec3 SceneBuilder::pointInView(double u, double v, double z_mm) const {
    return {u * fov_.tanHalfX * z_mm, v * fov_.tanHalfY * z_mm, z_mm};
}

Vec3 SceneBuilder::randomPointInView(double margin, Range z_mm) {
    const double u = random_.uniform(-1.0 + margin, 1.0 - margin);
    const double v = random_.uniform(-1.0 + margin, 1.0 - margin);
    return pointInView(u, v, drawIn(random_, z_mm));
}

std::vector<Vec3> SceneBuilder::wanderingCurve(Vec3 start, Vec3 direction, double length_mm,
                                               double curl, Vec3 pull, double step_mm) {
    const int steps = std::max(2, static_cast<int>(length_mm / step_mm + 0.5));
    const double step = length_mm / steps;
    std::vector<Vec3> points;
    points.reserve(static_cast<std::size_t>(steps) + 1);
    Vec3 p = start;
    Vec3 d = normalised(direction);
    // The turn rate itself drifts slowly, so curves bend smoothly instead of jittering.
    Vec3 turn = randomUnit(random_) * (curl * 0.5);
    points.push_back(p);
    for (int i = 0; i < steps; ++i) {
        turn = normalised(turn + randomUnit(random_) * 0.35) * (curl * 0.5);
        d = normalised(d + (turn + pull) * (step / 40.0));
        p = p + d * step;
        points.push_back(p);
    }
    return points;
}

int SceneBuilder::addMaterial(const Material& material) {
    scene_.materials.push_back(material);
    return static_cast<int>(scene_.materials.size()) - 1;
}

int SceneBuilder::addColourMaterial(Colour colour, double specular, std::uint8_t label) {
    Material m;
    m.r = colour.r;
    m.g = colour.g;
    m.b = colour.b;
    m.specular = specular;
    m.label = label;
    return addMaterial(m);
}

int SceneBuilder::fruitMaterial() {
    // A brightness shift shared by the channels and a smaller shift of hue.
    const double v = params_.fruitColourVariation;
    const double shade = random_.uniform(-v, v);
    Colour c = params_.fruitColour;
    c.r = std::clamp(c.r + shade + random_.uniform(-0.4 * v, 0.4 * v), 0.0, 255.0);
    c.g = std::clamp(c.g + shade * 0.6 + random_.uniform(-0.4 * v, 0.4 * v), 0.0, 255.0);
    c.b = std::clamp(c.b + shade * 0.3 + random_.uniform(-0.3 * v, 0.3 * v), 0.0, 255.0);
    return addColourMaterial(c, 0.35, 1);
}

int SceneBuilder::addBranch(std::vector<Vec3> centreline, double radiusTop_mm, double radiusEnd_mm,
                            bool fruitBearing, int material) {
    SceneObject o;
    o.id = static_cast<int>(scene_.objects.size()) + 1;
    o.kind = ObjectKind::kBranch;
    o.fruitBearing = fruitBearing;
    const std::size_t n = centreline.size();
    o.radius_mm.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        const double t = n > 1 ? static_cast<double>(i) / static_cast<double>(n - 1) : 0.0;
        o.radius_mm[i] = radiusTop_mm + (radiusEnd_mm - radiusTop_mm) * t;
    }
    for (std::size_t i = 0; i + 1 < n; ++i) {
        scene_.capsules.push_back({centreline[i], centreline[i + 1],
                                   0.5 * (o.radius_mm[i] + o.radius_mm[i + 1]), o.id, material});
    }
    o.centreline = std::move(centreline);
    scene_.objects.push_back(std::move(o));
    return scene_.objects.back().id;
}

int SceneBuilder::addFruit(Vec3 centre_mm, double radius_mm, int branch, int material) {
    SceneObject o;
    o.id = static_cast<int>(scene_.objects.size()) + 1;
    o.kind = ObjectKind::kFruit;
    o.centre_mm = centre_mm;
    o.fruitRadius_mm = radius_mm;
    o.branch = branch;
    if (branch > 0) {
        // Guava paper Sec. 2.2.4: the pose is the unit vector from the nearest mother-branch
        // point to the fruit centre.
        const Vec3 nearest = nearestOnPolyline(object(branch).centreline, centre_mm);
        o.pose = normalised(centre_mm - nearest);
        object(branch).fruits.push_back(o.id);
    }
    scene_.spheres.push_back({centre_mm, radius_mm, o.id, material});
    scene_.objects.push_back(o);
    return o.id;
}

int SceneBuilder::addBunch(int branch) {
    SceneObject o;
    o.id = static_cast<int>(scene_.objects.size()) + 1;
    o.kind = ObjectKind::kBunch;
    o.fruits = object(branch).fruits;
    o.boxMin_mm = Vec3{1e300, 1e300, 1e300};
    o.boxMax_mm = Vec3{-1e300, -1e300, -1e300};
    for (int f : o.fruits) {
        const SceneObject& fruit = object(f);
        const Vec3 r{fruit.fruitRadius_mm, fruit.fruitRadius_mm, fruit.fruitRadius_mm};
        const Vec3 lo = fruit.centre_mm - r;
        const Vec3 hi = fruit.centre_mm + r;
        o.boxMin_mm = {std::min(o.boxMin_mm.x, lo.x), std::min(o.boxMin_mm.y, lo.y), std::min(o.boxMin_mm.z, lo.z)};
        o.boxMax_mm = {std::max(o.boxMax_mm.x, hi.x), std::max(o.boxMax_mm.y, hi.y), std::max(o.boxMax_mm.z, hi.z)};
    }
    // Litchi long/close paper: the close stage looks at one bunch from about 100 mm; the camera
    // goes there along the line of sight from the far shot.
    const Vec3 centre = lerp(o.boxMin_mm, o.boxMax_mm, 0.5);
    const double depth_mm = o.boxMax_mm.z - o.boxMin_mm.z;
    o.approach_mm = centre - normalised(centre) * (0.5 * depth_mm + kCloseShotDistance_mm);
    scene_.objects.push_back(o);
    return o.id;
}

int SceneBuilder::addObject(SceneObject object) {
    object.id = static_cast<int>(scene_.objects.size()) + 1;
    scene_.objects.push_back(std::move(object));
    return scene_.objects.back().id;
}

void SceneBuilder::addStalk(Vec3 a_mm, Vec3 b_mm, double radius_mm, int branch, int material) {
    scene_.capsules.push_back({a_mm, b_mm, radius_mm, branch, material});
}

void SceneBuilder::addLeaf(Vec3 centre_mm, Vec3 normal, double length_mm, double width_mm,
                           int material) {
    const Vec3 n = normalised(normal);
    // Any direction not along the normal, made perpendicular to it.
    Vec3 along = randomUnit(random_);
    along = normalised(along - n * dot(along, n));
    Leaf leaf;
    leaf.centre_mm = centre_mm;
    leaf.axisLength = along;
    leaf.axisWidth = normalised(cross(n, along));
    leaf.halfLength_mm = 0.5 * length_mm;
    leaf.halfWidth_mm = 0.5 * width_mm;
    leaf.material = material;
    scene_.leaves.push_back(leaf);
}

void SceneBuilder::addLeafNear(Vec3 anchor_mm, double spread_mm, int material) {
    const Vec3 offsetDirection = randomUnit(random_);
    const Vec3 c = anchor_mm + offsetDirection * random_.uniform(0.3 * spread_mm, spread_mm);
    if (c.z < params_.fault.minRange_mm * 0.6) return;  // never a leaf glued to the lens
    // Leaves turn towards the light and the open side of the tree, roughly facing the camera.
    const Vec3 normal = randomUnit(random_) + Vec3{0.0, -0.3, -1.1};
    const double length = drawIn(random_, params_.leafLength_mm);
    const double width = drawIn(random_, params_.leafWidth_mm);
    addLeaf(c, normal, length, width, material);
}

int SceneBuilder::leafMaterial() {
    const double shade = random_.uniform(-18.0, 18.0);
    Material m;
    m.r = std::clamp(params_.leafColour.r + shade * 0.6, 0.0, 255.0);
    m.g = std::clamp(params_.leafColour.g + shade, 0.0, 255.0);
    m.b = std::clamp(params_.leafColour.b + shade * 0.5, 0.0, 255.0);
    m.specular = 0.12;  // waxy upper side
    m.label = 3;
    m.midribR = params_.leafMidribColour.r;
    m.midribG = params_.leafMidribColour.g;
    m.midribB = params_.leafMidribColour.b;
    return addMaterial(m);
}

void SceneBuilder::scatterLeaves(int count) {
    constexpr int kShades = 4;
    int shades[kShades];
    for (int& s : shades) s = leafMaterial();
    std::vector<Vec3> anchors;
    for (const SceneObject& o : scene_.objects) {
        if (o.kind == ObjectKind::kBranch) {
            for (std::size_t i = 0; i < o.centreline.size(); i += 4) anchors.push_back(o.centreline[i]);
        }
    }
    const Range depth{params_.distance_mm.lo - 120.0, params_.distance_mm.hi + 350.0};
    for (int i = 0; i < count; ++i) {
        if (!anchors.empty() && random_.below(2) == 0) {
            const Vec3 a = anchors[random_.below(static_cast<std::uint32_t>(anchors.size()))];
            addLeafNear(a, params_.leafLength_mm.hi, shades[random_.below(kShades)]);
        } else {
            const Vec3 anchor = randomPointInView(-0.1, depth);
            addLeafNear(anchor, 1.0, shades[random_.below(kShades)]);
        }
    }
}

bool SceneBuilder::overlapsFruit(Vec3 centre_mm, double radius_mm, double overlapShare) const {
    for (const Sphere& s : scene_.spheres) {
        const double d = norm(s.centre_mm - centre_mm);
        const double allowed = s.radius_mm + radius_mm - overlapShare * std::min(s.radius_mm, radius_mm);
        if (d < allowed) return true;
    }
    return false;
}

std::vector<int> addMainBranches(SceneBuilder& b) {
    const SceneParams& p = b.params();
    std::vector<int> ids;
    const int material = b.addColourMaterial(p.mainBranchColour, 0.02, 2);
    for (int i = 0; i < p.mainBranches; ++i) {
        // From one side of the view towards the other, in the upper part, slightly rising or
        // falling, a little behind the fruit.
        const double z = drawIn(b.random(), Range{p.distance_mm.lo + 50.0, p.distance_mm.hi + 150.0});
        const bool fromLeft = b.random().below(2) == 0;
        const double v0 = b.random().uniform(-0.95, 0.5);
        const Vec3 start = b.pointInView(fromLeft ? -1.3 : 1.3, v0, z);
        const double v1 = v0 + b.random().uniform(-0.5, 0.5);
        const double z1 = z + b.random().uniform(-150.0, 150.0);
        const Vec3 end = b.pointInView(fromLeft ? 1.3 : -1.3, v1, z1);
        const double length = norm(end - start);
        std::vector<Vec3> line = b.wanderingCurve(start, end - start, length, 0.15, Vec3{}, 12.0);
        const double r = drawIn(b.random(), p.mainBranchRadius_mm);
        ids.push_back(b.addBranch(std::move(line), r, r * 0.75, false, material));
    }
    return ids;
}

Scene buildScene(const SceneParams& params, FieldOfView fov, Random& random) {
    Scene scene;
    scene.backgroundDepth_mm = params.backgroundDepth_mm;
    scene.backgroundSeed = random.next();
    SceneBuilder builder(scene, params, fov, random);
    switch (params.crop) {
        case Crop::kLitchi:
            if (params.view == View::kClose) {
                buildLitchiClose(builder);
            } else {
                buildLitchi(builder);
            }
            break;
        case Crop::kGuava: buildGuava(builder); break;
        case Crop::kCitrus: buildCitrus(builder); break;
    }
    return scene;
}

}  // namespace pickline::scenegen
