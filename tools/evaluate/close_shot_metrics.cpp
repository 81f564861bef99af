#include "tools/evaluate/close_shot_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "tools/evaluate/line_geometry.hpp"
#include "tools/evaluate/line_metrics.hpp"

namespace pickline {
namespace {

const TruthBunch* shotBunch(const TruthFrame& truth) {
    const TruthBunch* best = nullptr;
    double bestOff = std::numeric_limits<double>::infinity();
    for (const TruthBunch& b : truth.bunches) {
        const Eigen::Vector3d c = 0.5 * (b.boxMin_mm + b.boxMax_mm);
        if (!(c.z() > 0.0)) continue;
        const double off = std::hypot(c.x() / c.z(), c.y() / c.z());
        if (off < bestOff) {
            bestOff = off;
            best = &b;
        }
    }
    return best;
}

const TruthBranch* stemOf(const TruthFrame& truth, const TruthBunch& bunch) {
    if (bunch.fruits.empty()) return nullptr;
    for (const TruthBranch& b : truth.branches) {
        if (b.fruitBearing && std::find(b.fruits.begin(), b.fruits.end(), bunch.fruits.front()) != b.fruits.end()) return &b;
    }
    for (const TruthFruit& f : truth.fruits) {
        if (f.id != bunch.fruits.front() || !f.branch) continue;
        for (const TruthBranch& b : truth.branches) {
            if (b.id == *f.branch) return &b;
        }
    }
    return nullptr;
}

std::optional<std::int64_t> mainFork(const TruthFrame& truth, std::int64_t bunch) {
    std::optional<std::int64_t> id;
    double top = std::numeric_limits<double>::infinity();
    for (const TruthStemBifurcation& s : truth.stemBifurcations) {
        if (s.bunch != bunch || !(s.centre_mm.y() < top)) continue;
        top = s.centre_mm.y();
        id = s.id;
    }
    return id;
}

Eigen::Vector3d pickingPoint(const PredictedLine& line) { return line.pickingPoint_mm.value_or(line.p0_mm); }

bool onStem(const PredictedLine& line, const Eigen::Vector3d& t0, const Eigen::Vector3d& t1, const CloseShotOptions& o,
            const Eigen::Vector3d& point) {
    return lineAngle_deg(predictedDirection(line), t1 - t0) <= o.maxAngle_deg &&
           pointSegmentDistance_mm(point, t0, t1) <= o.maxPickDistance_mm;
}

}  // namespace

const char* closeShotCategoryName(CloseShotCategory c) noexcept {
    switch (c) {
        case CloseShotCategory::kCorrect: return "correct";
        case CloseShotCategory::kTooLongOrShort: return "too_long_or_short";
        case CloseShotCategory::kIntermittent: return "intermittent";
        case CloseShotCategory::kOffset: return "offset";
        case CloseShotCategory::kNotFound: return "not_found";
    }
    return "?";
}

bool closeShotSuccess(CloseShotCategory c) noexcept {
    return c == CloseShotCategory::kCorrect || c == CloseShotCategory::kTooLongOrShort ||
           c == CloseShotCategory::kIntermittent;
}

double CloseShotReport::successRate() const {
    return scored == 0 ? std::numeric_limits<double>::quiet_NaN()
                       : static_cast<double>(successes) / static_cast<double>(scored);
}

void CloseShotScorer::addFrame(const TruthFrame& truth, const TargetsFrame* predicted) {
    const TruthBunch* bunch = shotBunch(truth);
    const TruthBranch* stem = bunch == nullptr ? nullptr : stemOf(truth, *bunch);
    if (stem == nullptr) {
        ++withoutStem_;
        return;
    }
    if (stem->visible_px == 0) ++hiddenStem_;
    CloseShotResult r;
    r.frame = truth.frame;
    r.bunchId = bunch->id;
    r.stemId = stem->id;
    r.mainForkId = mainFork(truth, bunch->id);
    if (predicted == nullptr || predicted->lines.empty()) {
        results_.push_back(r);
        return;
    }
    const Eigen::Vector3d& t0 = stem->p0_mm;
    const Eigen::Vector3d& t1 = stem->p1_mm;
    const PredictedLine& line = predicted->lines.front();
    const Eigen::Vector3d pick = pickingPoint(line);
    r.predictionId = line.id;
    r.angle_deg = lineAngle_deg(predictedDirection(line), t1 - t0);
    r.pickDistance_mm = pointSegmentDistance_mm(pick, t0, t1);
    // Extent along T: 0 at p0, length at p1.
    const double length = (t1 - t0).norm();
    const Eigen::Vector3d u = (t1 - t0) / length;
    const double s0 = (line.p0_mm - t0).dot(u);
    const double s1 = (line.p1_mm - t0).dot(u);
    const double lo = std::min(s0, s1);
    const double hi = std::max(s0, s1);
    r.coverage = std::max(0.0, std::min(hi, length) - std::max(lo, 0.0)) / length;
    r.overhang_mm = std::max({0.0, -lo, hi - length});
    if (!onStem(line, t0, t1, options_, pick)) {
        r.category = CloseShotCategory::kOffset;
    } else {
        bool pieces = false;
        for (std::size_t i = 1; i < predicted->lines.size(); ++i) {
            const PredictedLine& other = predicted->lines[i];
            pieces = pieces || onStem(other, t0, t1, options_, 0.5 * (other.p0_mm + other.p1_mm));
        }
        if (pieces) {
            r.category = CloseShotCategory::kIntermittent;
        } else if (*r.coverage < options_.minCoverage || *r.overhang_mm > options_.maxOverhang_mm) {
            r.category = CloseShotCategory::kTooLongOrShort;
        } else {
            r.category = CloseShotCategory::kCorrect;
        }
    }
    results_.push_back(r);
}

CloseShotReport CloseShotScorer::report() const {
    CloseShotReport r;
    r.options = options_;
    r.withoutStem = withoutStem_;
    r.hiddenStem = hiddenStem_;
    r.results = results_;
    r.scored = results_.size();
    std::vector<double> angles;
    std::vector<double> picks;
    for (const CloseShotResult& s : results_) {
        ++r.counts[static_cast<int>(s.category)];
        r.successes += closeShotSuccess(s.category) ? 1u : 0u;
        if (s.angle_deg) angles.push_back(*s.angle_deg);
        if (s.pickDistance_mm) picks.push_back(*s.pickDistance_mm);
    }
    r.angle_deg = summarize(angles);
    r.pickDistance_mm = summarize(picks);
    return r;
}

}  // namespace pickline
