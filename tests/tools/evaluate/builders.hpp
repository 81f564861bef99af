// Small constructors of truth and predicted objects for the evaluator's tests.
#pragma once

#include <optional>

#include <Eigen/Core>

#include "tools/evaluate/targets_file.hpp"
#include "tools/evaluate/truth.hpp"

namespace pickline::test {

inline TruthBranch trueBranch(std::int64_t id, Eigen::Vector3d p0, Eigen::Vector3d p1,
                              std::int64_t visible_px = 100, bool fruitBearing = true,
                              std::optional<Eigen::Vector3d> pick = std::nullopt) {
    TruthBranch b;
    b.id = id;
    b.fruitBearing = fruitBearing;
    b.p0_mm = p0;
    b.p1_mm = p1;
    b.visible_px = visible_px;
    b.pickingPoint_mm = pick;
    return b;
}

inline PredictedLine predictedLine(std::int64_t id, Eigen::Vector3d p0, Eigen::Vector3d p1,
                                   std::optional<Eigen::Vector3d> pick = std::nullopt) {
    PredictedLine l;
    l.id = id;
    l.p0_mm = p0;
    l.p1_mm = p1;
    l.pickingPoint_mm = pick;
    return l;
}

inline TruthFruit trueFruit(std::int64_t id, Eigen::Vector3d centre, double radius_mm,
                            std::int64_t visible_px = 100,
                            std::optional<Eigen::Vector3d> pose = std::nullopt) {
    TruthFruit f;
    f.id = id;
    f.centre_mm = centre;
    f.radius_mm = radius_mm;
    f.visible_px = visible_px;
    f.pose = pose;
    return f;
}

inline PredictedFruit predictedFruit(std::int64_t id, Eigen::Vector3d centre,
                                     std::optional<double> radius_mm = std::nullopt,
                                     std::optional<Eigen::Vector3d> pose = std::nullopt) {
    PredictedFruit f;
    f.id = id;
    f.centre_mm = centre;
    f.radius_mm = radius_mm;
    f.pose = pose;
    return f;
}

}  // namespace pickline::test
