#include "tools/evaluate/line_metrics.hpp"

#include <limits>

#include "tools/evaluate/assignment.hpp"
#include "tools/evaluate/line_geometry.hpp"

namespace pickline {
namespace {

constexpr double kRefused = std::numeric_limits<double>::infinity();

std::vector<const TruthBranch*> select(const TruthFrame& truth, bool fruitBearing, bool visible) {
    std::vector<const TruthBranch*> out;
    for (const TruthBranch& b : truth.branches) {
        if (b.fruitBearing == fruitBearing && (b.visible_px > 0) == visible) out.push_back(&b);
    }
    return out;
}

double cost(const PredictedLine& p, const TruthBranch& t, double gate_mm) {
    const double d = segmentDistance_mm(p.p0_mm, p.p1_mm, t.p0_mm, t.p1_mm);
    return d <= gate_mm ? d : kRefused;
}

}  // namespace

Eigen::Vector3d predictedDirection(const PredictedLine& line) {
    if (line.p0_mm != line.p1_mm) return line.p1_mm - line.p0_mm;
    return line.direction.value_or(Eigen::Vector3d::UnitX());
}

void LineScorer::addFrame(const TruthFrame& truth, const TargetsFrame* predicted) {
    const auto expected = select(truth, true, true);
    const auto hidden = select(truth, true, false);
    const auto fruitless = select(truth, false, true);
    const auto fruitlessHidden = select(truth, false, false);
    counts_.expected += expected.size();
    if (predicted == nullptr) {
        counts_.falseNegatives += expected.size();
        return;
    }
    const std::vector<PredictedLine>& lines = predicted->lines;
    counts_.predictions += lines.size();
    std::vector<bool> taken(lines.size(), false);

    auto against = [&](const std::vector<const TruthBranch*>& set) {
        return matchRemaining(taken, static_cast<int>(set.size()), [&](int p, int t) {
            return cost(lines[static_cast<std::size_t>(p)], *set[static_cast<std::size_t>(t)],
                        gate_mm_);
        });
    };
    const auto matched = against(expected);
    for (const MatchedPair& m : matched) {
        const PredictedLine& p = lines[static_cast<std::size_t>(m.prediction)];
        const TruthBranch& t = *expected[static_cast<std::size_t>(m.truth)];
        LineMatch lm;
        lm.frame = truth.frame;
        lm.predictionId = p.id;
        lm.truthId = t.id;
        lm.distance_mm = m.cost;
        lm.angle_deg = lineAngle_deg(predictedDirection(p), t.p1_mm - t.p0_mm);
        if (p.pickingPoint_mm && t.pickingPoint_mm) {
            lm.pickingPointError_mm = (*p.pickingPoint_mm - *t.pickingPoint_mm).norm();
        }
        matches_.push_back(lm);
    }
    counts_.truePositives += matched.size();
    counts_.falseNegatives += expected.size() - matched.size();
    counts_.ignored += against(hidden).size();

    // Classify the false positives (diagnostics only: each stays one false positive).
    std::vector<const TruthBranch*> matchedTruth;
    for (const MatchedPair& m : matched) matchedTruth.push_back(expected[static_cast<std::size_t>(m.truth)]);
    std::vector<const TruthBranch*> anyFruitless = fruitless;
    anyFruitless.insert(anyFruitless.end(), fruitlessHidden.begin(), fruitlessHidden.end());
    for (std::size_t i = 0; i < lines.size(); ++i) {
        if (taken[i]) continue;
        ++counts_.falsePositives;
        auto near = [&](const std::vector<const TruthBranch*>& set) {
            for (const TruthBranch* t : set) {
                if (cost(lines[i], *t, gate_mm_) != kRefused) return true;
            }
            return false;
        };
        if (near(matchedTruth)) {
            ++counts_.duplicates;
        } else if (near(anyFruitless)) {
            ++onFruitless_;
        }
    }
}

LineReport LineScorer::report() const {
    LineReport r;
    r.gate_mm = gate_mm_;
    r.counts = counts_;
    r.onFruitless = onFruitless_;
    r.matches = matches_;
    std::vector<double> angles;
    std::vector<double> distances;
    std::vector<double> picking;
    for (const LineMatch& m : matches_) {
        angles.push_back(m.angle_deg);
        distances.push_back(m.distance_mm);
        if (m.pickingPointError_mm) picking.push_back(*m.pickingPointError_mm);
    }
    r.angle_deg = summarize(angles);
    r.distance_mm = summarize(distances);
    r.pickingPointError_mm = summarize(picking);
    return r;
}

}  // namespace pickline
