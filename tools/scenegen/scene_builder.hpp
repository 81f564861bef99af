// Building blocks shared by the crop scenes: random draws, wandering 3D curves, tubes made of
// capsule chains, truth objects, fruits and leaves. A SceneBuilder appends to one Scene.
//
// Rule for every scene file: each random draw is its own statement, or an element of a braced list
// (evaluated left to right). Function arguments and the operands of + or * are evaluated in an
// unspecified order, which differs between the x86_64 and aarch64 compilers, and would make the
// scenes differ between machines.
#pragma once

#include <vector>

#include "algorithms/core/random.hpp"
#include "tools/scenegen/scene.hpp"
#include "tools/scenegen/scene_params.hpp"

namespace pickline::scenegen {

// Where objects must go to be seen: tangents of the half field of view shared by both cameras.
struct FieldOfView {
    double tanHalfX = 0.8;
    double tanHalfY = 0.5;
};

Vec3 randomUnit(Random& random);
double drawIn(Random& random, Range range);
int drawIn(Random& random, CountRange range);

// The point of the polyline nearest to `p` (segments, not just samples).
Vec3 nearestOnPolyline(const std::vector<Vec3>& polyline, Vec3 p);

// Distance from a bunch's front to the camera for the close shot (litchi long/close paper).
inline constexpr double kCloseShotDistance_mm = 100.0;

class SceneBuilder {
public:
    SceneBuilder(Scene& scene, const SceneParams& params, FieldOfView fov, Random& random)
        : scene_(scene), params_(params), fov_(fov), random_(random) {}

    // A point in view at depth z: u, v in [-1, 1] span the shared field of view.
    Vec3 pointInView(double u, double v, double z_mm) const;
    Vec3 randomPointInView(double margin, Range z_mm);

    // A smooth curve of `length_mm` from `start` heading along `direction`: each step turns by a
    // random amount (`curl`) and is pulled towards `pull`. Samples `step_mm` apart.
    std::vector<Vec3> wanderingCurve(Vec3 start, Vec3 direction, double length_mm, double curl,
                                     Vec3 pull, double step_mm = 6.0);

    int addMaterial(const Material& material);
    int addColourMaterial(Colour colour, double specular, std::uint8_t label);
    int fruitMaterial();  // the crop's fruit colour with per-fruit variation

    // A branch object whose tube follows `centreline`, radius tapering from `radiusTop_mm` to
    // `radiusEnd_mm`. Returns its id.
    int addBranch(std::vector<Vec3> centreline, double radiusTop_mm, double radiusEnd_mm,
                  bool fruitBearing, int material);
    // A fruit sphere carried by `branch` (0 = none); its pose is computed from that branch's
    // centreline. Returns its id.
    int addFruit(Vec3 centre_mm, double radius_mm, int branch, int material);
    // A bunch object (far view) around the fruits of fruit-bearing `branch`; it has no pixels of its
    // own. Returns its id.
    int addBunch(int branch);
    // Any other truth object (close view forks): its id is assigned here. Returns the id.
    int addObject(SceneObject object);
    // A thin stalk capsule drawn as part of object `branch`, not part of its centreline.
    void addStalk(Vec3 a_mm, Vec3 b_mm, double radius_mm, int branch, int material);
    void addLeaf(Vec3 centre_mm, Vec3 normal, double length_mm, double width_mm, int material);
    // A leaf of the configured size near `anchor_mm` (within `spread_mm`), facing the camera.
    void addLeafNear(Vec3 anchor_mm, double spread_mm, int material);

    // A leaf material: the configured leaf colour in one of a few shades, with its midrib.
    int leafMaterial();
    // Leaves scattered through the tree volume, half of them near the branches.
    void scatterLeaves(int count);

    SceneObject& object(int id) { return scene_.objects[static_cast<std::size_t>(id - 1)]; }
    Random& random() { return random_; }
    const SceneParams& params() const { return params_; }

    // True when a sphere at `centre` of `radius` would overlap an existing fruit by more than
    // `overlapShare` of the smaller radius.
    bool overlapsFruit(Vec3 centre_mm, double radius_mm, double overlapShare) const;

private:
    Scene& scene_;
    const SceneParams& params_;
    FieldOfView fov_;
    Random& random_;
};

// The crops (litchi_scene.cpp, guava_scene.cpp, citrus_scene.cpp).
void buildLitchi(SceneBuilder& builder);
void buildGuava(SceneBuilder& builder);
void buildCitrus(SceneBuilder& builder);
// The litchi close shot (litchi_close_scene.cpp): one bunch in front of the camera, neighbours in part.
void buildLitchiClose(SceneBuilder& builder);
// Main branches crossing the view (shared by all crops); returns their ids.
std::vector<int> addMainBranches(SceneBuilder& builder);

// The scene of one frame, drawn from `random`.
Scene buildScene(const SceneParams& params, FieldOfView fov, Random& random);

}  // namespace pickline::scenegen
