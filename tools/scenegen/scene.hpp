// A generated scene: the primitives the renderer intersects (spheres, capsules, leaf ellipses) and
// the objects they belong to, with the exact geometry ground truth is computed from. Everything is
// in millimetres in the depth camera frame (x right, y down, z forward; "up" is -y).
#pragma once

#include <cstdint>
#include <vector>

#include "tools/scenegen/vec3.hpp"

namespace pickline::scenegen {

enum class ObjectKind : std::uint8_t { kBranch, kFruit, kBunch, kStemBifurcation };

// A truth object (REPLAY-FORMAT.md, truth.json). Leaves are not objects: their pixels carry the
// leaf label and instance 0.
struct SceneObject {
    int id = 0;                        // instance id, 1-based; index in Scene::objects is id - 1
    ObjectKind kind = ObjectKind::kBranch;
    bool fruitBearing = false;
    std::vector<Vec3> centreline;      // branches: samples along the axis, top (-y) first
    std::vector<double> radius_mm;     // branches: tube radius at each centreline sample
    Vec3 pickingPoint_mm;              // fruit-bearing branches
    std::vector<int> fruits;           // fruit-bearing branches and bunches: ids of their fruits
    Vec3 centre_mm;                    // fruits
    double fruitRadius_mm = 0.0;       // fruits
    int branch = 0;                    // fruits: the id of the branch carrying it (0 = none)
    Vec3 pose;                         // fruits: unit vector, nearest branch point -> centre
    Vec3 boxMin_mm;                    // bunches (far view): axis-aligned box around its fruits
    Vec3 boxMax_mm;
    Vec3 approach_mm;                  // bunches: where a close shot of the bunch is taken from
    // Close view. Branches and fruits: the bunch they belong to (0 = none); its pixels are labelled
    // bunch (4) with the bunch's instance id. Forks: their bunch; `branch` is the bunch's stem.
    int bunch = 0;
    // Fruit-bearing stems of the close view: the picking point is chosen on the visible part of the
    // centreline when the truth is measured (ground_truth.cpp), not when the scene is built.
    bool pickOnVisibleStem = false;
    // Forks (close view): centre_mm is the junction; the parent stem from the junction upwards and
    // each daughter from the junction downwards, as far as the labelled quadrilateral reaches
    // (close_labels.hpp); forkRadius_mm is the parent stem's radius there.
    std::vector<Vec3> forkParent;
    std::vector<std::vector<Vec3>> forkDaughters;
    double forkRadius_mm = 0.0;
};

struct Sphere {
    Vec3 centre_mm;
    double radius_mm = 0.0;
    int object = 0;      // instance id
    int material = 0;    // index in Scene::materials
};

// A capsule: the set of points within radius of the segment a-b. Chains of capsules with shared
// ends make smooth tubes.
struct Capsule {
    Vec3 a_mm;
    Vec3 b_mm;
    double radius_mm = 0.0;
    int object = 0;      // instance id
    int material = 0;
};

// A flat ellipse: centre, unit axes along its length and width, half-lengths.
struct Leaf {
    Vec3 centre_mm;
    Vec3 axisLength;
    Vec3 axisWidth;
    double halfLength_mm = 0.0;
    double halfWidth_mm = 0.0;
    int material = 0;
};

struct Material {
    double r = 0.0;   // base colour, 0..255
    double g = 0.0;
    double b = 0.0;
    double specular = 0.0;   // strength of the highlight (fruit skin shines, bark does not)
    std::uint8_t label = 0;  // labels.png class
    double midribR = 0.0;    // leaves: colour of the central vein
    double midribG = 0.0;
    double midribB = 0.0;
};

struct Scene {
    std::vector<SceneObject> objects;
    std::vector<Sphere> spheres;
    std::vector<Capsule> capsules;
    std::vector<Leaf> leaves;
    std::vector<Material> materials;
    double backgroundDepth_mm = 2600.0;
    std::uint64_t backgroundSeed = 0;  // pattern of far canopy and sky
};

}  // namespace pickline::scenegen
