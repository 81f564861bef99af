// Ground truth of one rendered frame (REPLAY-FORMAT.md, truth.json), measured on the rendered
// colour image the way the papers measured it: a branch's line is the PCA line of the centreline
// points whose colour pixel shows that branch, clipped to their extent; visible_px counts the
// object's colour pixels.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "algorithms/core/camera_model.hpp"
#include "tools/scenegen/pca_line.hpp"
#include "tools/scenegen/scene.hpp"
#include "tools/scenegen/vec3.hpp"

namespace pickline::scenegen {

struct ObjectTruth {
    int id = 0;
    ObjectKind kind = ObjectKind::kBranch;
    std::int64_t visiblePx = 0;
    // Branches.
    bool fruitBearing = false;
    Line3 line;
    Vec3 pickingPoint_mm;
    std::vector<int> fruits;
    std::vector<Vec3> visibleCentreline;  // depth-frame samples whose colour pixel shows the branch
    // Fruits.
    Vec3 centre_mm;
    double radius_mm = 0.0;
    int branch = 0;
    Vec3 pose;
    // Bunches (far and close views).
    Vec3 boxMin_mm;
    Vec3 boxMax_mm;
    Vec3 approach_mm;
    // Stem bifurcations (close view): centre_mm is the junction; the bunch id.
    int bunch = 0;
};

struct FrameTruth {
    int frame = 0;
    std::vector<ObjectTruth> objects;  // in id order
};

// Spacing of the centreline samples tested for visibility.
inline constexpr double kCentrelineSample_mm = 1.0;

// Shortest truth line: a branch whose visible samples all lie within this of each other takes the
// line of the centreline piece around them instead (REPLAY-FORMAT.md: a line has two distinct ends).
inline constexpr double kMinTruthLine_mm = 0.05;

// The truth line of a branch from its visible centreline samples, samples[firstVisible ..
// lastVisible] of the resampled centreline `samples`: their PCA line, or, when they coincide (one
// sample seen through a gap in the leaves), the PCA line of the shortest centreline piece around
// them that has a length.
Line3 visibleLine(const std::vector<Vec3>& visible, const std::vector<Vec3>& samples, std::size_t firstVisible,
                  std::size_t lastVisible);

// Centreline of a branch resampled every kCentrelineSample_mm (depth frame).
std::vector<Vec3> resampleCentreline(const std::vector<Vec3>& centreline);

// The colour pixel (rounded) that a depth-frame point falls on; false when outside the image.
bool colourPixelOf(const CameraModel& colour, const Pose& colourFromDepth, Vec3 p_mm, int& u, int& v);

// `objects` is the object each colour pixel shows (the instance map, except in the close view,
// whose instance map shows bunches and forks); `colourFromDepth` the pose it was rendered with.
// Close-view fruit-bearing stems (pickOnVisibleStem) get their picking point on the centreline half
// way between the main fork (the centreline's lower end) and the uppermost visible sample.
FrameTruth computeTruth(int frame, const Scene& scene, const CameraModel& colour, const Pose& colourFromDepth,
                        const std::vector<std::uint16_t>& objects);

// truth.json text: keys as REPLAY-FORMAT.md, millimetres rounded to 0.01, poses to 1e-4.
std::string truthJson(const FrameTruth& truth);

}  // namespace pickline::scenegen
