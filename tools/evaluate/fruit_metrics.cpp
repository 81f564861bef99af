#include "tools/evaluate/fruit_metrics.hpp"

#include <limits>

#include "tools/evaluate/assignment.hpp"
#include "tools/evaluate/line_geometry.hpp"

namespace pickline {
namespace {

constexpr double kRefused = std::numeric_limits<double>::infinity();

std::vector<const TruthFruit*> select(const TruthFrame& truth, bool visible) {
    std::vector<const TruthFruit*> out;
    for (const TruthFruit& f : truth.fruits) {
        if ((f.visible_px > 0) == visible) out.push_back(&f);
    }
    return out;
}

double shareWithin(const std::vector<double>& values, double limit) {
    if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
    std::size_t inside = 0;
    for (double v : values) inside += v <= limit ? 1u : 0u;
    return static_cast<double>(inside) / static_cast<double>(values.size());
}

// The fruit's mother branch is listed in the frame with visible_px 0.
bool motherBranchHidden(const TruthFrame& truth, const TruthFruit& fruit) {
    if (!fruit.branch) return false;
    for (const TruthBranch& b : truth.branches) {
        if (b.id == *fruit.branch) return b.visible_px <= 0;
    }
    return false;
}

}  // namespace

double FruitScorer::gateFor(const TruthFruit& truth) const {
    return gate_mm_ > 0.0 ? gate_mm_ : truth.radius_mm;
}

void FruitScorer::addFrame(const TruthFrame& truth, const TargetsFrame* predicted) {
    const auto expected = select(truth, true);
    const auto hidden = select(truth, false);
    counts_.expected += expected.size();
    if (predicted == nullptr) {
        counts_.falseNegatives += expected.size();
        return;
    }
    const std::vector<PredictedFruit>& fruits = predicted->fruits;
    counts_.predictions += fruits.size();
    std::vector<bool> taken(fruits.size(), false);
    auto costOf = [&](const PredictedFruit& p, const TruthFruit& t) {
        const double d = (p.centre_mm - t.centre_mm).norm();
        return d <= gateFor(t) ? d : kRefused;
    };
    auto against = [&](const std::vector<const TruthFruit*>& set) {
        return matchRemaining(taken, static_cast<int>(set.size()), [&](int p, int t) {
            return costOf(fruits[static_cast<std::size_t>(p)], *set[static_cast<std::size_t>(t)]);
        });
    };
    const auto matched = against(expected);
    std::vector<const TruthFruit*> matchedTruth;
    for (const MatchedPair& m : matched) {
        const PredictedFruit& p = fruits[static_cast<std::size_t>(m.prediction)];
        const TruthFruit& t = *expected[static_cast<std::size_t>(m.truth)];
        matchedTruth.push_back(&t);
        FruitMatch fm;
        fm.frame = truth.frame;
        fm.predictionId = p.id;
        fm.truthId = t.id;
        fm.error_mm = p.centre_mm - t.centre_mm;
        fm.distance_mm = m.cost;
        if (p.radius_mm) fm.diameterError_mm = 2.0 * (*p.radius_mm - t.radius_mm);
        if (p.pose && t.pose) {
            if (motherBranchHidden(truth, t)) {
                ++poseHiddenBranch_;
            } else {
                fm.poseError_deg = vectorAngle_deg(*p.pose, *t.pose);
            }
        }
        fm.noBranch = p.branch && *p.branch < 0;
        matches_.push_back(fm);
    }
    counts_.truePositives += matched.size();
    counts_.falseNegatives += expected.size() - matched.size();
    counts_.ignored += against(hidden).size();
    for (std::size_t i = 0; i < fruits.size(); ++i) {
        if (taken[i]) continue;
        ++counts_.falsePositives;
        for (const TruthFruit* t : matchedTruth) {
            if (costOf(fruits[i], *t) != kRefused) {
                ++counts_.duplicates;
                break;
            }
        }
    }
}

FruitReport FruitScorer::report() const {
    FruitReport r;
    r.gate_mm = gate_mm_ > 0.0 ? gate_mm_ : 0.0;
    r.counts = counts_;
    r.matches = matches_;
    std::vector<double> x, y, z, distance, diameter, pose;
    for (const FruitMatch& m : matches_) {
        x.push_back(m.error_mm.x());
        y.push_back(m.error_mm.y());
        z.push_back(m.error_mm.z());
        distance.push_back(m.distance_mm);
        if (m.diameterError_mm) diameter.push_back(*m.diameterError_mm);
        if (m.poseError_deg) pose.push_back(*m.poseError_deg);
        r.matchedWithoutBranch += m.noBranch ? 1u : 0u;
    }
    r.poseHiddenBranch = poseHiddenBranch_;
    r.errorX_mm = summarize(x);
    r.errorY_mm = summarize(y);
    r.errorZ_mm = summarize(z);
    r.distance_mm = summarize(distance);
    r.diameterError_mm = summarize(diameter);
    r.poseError_deg = summarize(pose);
    r.poseWithin25 = shareWithin(pose, 25.0);
    r.poseWithin35 = shareWithin(pose, 35.0);
    r.poseWithin45 = shareWithin(pose, 45.0);
    return r;
}

}  // namespace pickline
