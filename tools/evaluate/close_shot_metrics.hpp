// The close-shot score of the litchi long/close paper (Sec. 3.3.3, Fig. 18, Table 3): in a `view:
// close` folder, each frame's predicted "point + line" against the fruit-bearing stem of the bunch
// the shot was taken of, sorted into the paper's four categories, of which three count as success.
//
// The truth's bunch of the shot is the one whose box centre lies nearest the optical axis (x/z,
// y/z of the depth camera): the camera is sent level with the top of that box, centred on it
// (the paper keeps the bunch whose mask centre is nearest the image centre). Its stem is the
// fruit-bearing branch carrying its first fruit; its main fork the uppermost (least y)
// stem_bifurcation of the bunch, reported for diagnosis.
//
// Rule, on the frame's first line (the one the controller is sent), with T the true stem segment
// [p0, p1] (its visible centreline above the main fork), the picking point P the line's
// picking_point_mm or else its upper end p0 (the paper picks at the line's top):
//   not found   no line (or the frame failed or is missing)                        failure
//   offset      the line's angle to T above maxAngle_deg, or P farther than
//               maxPickDistance_mm from T                                          failure
//   intermittent  another line of the frame also lies on T (within both limits,
//               by its midpoint): the stem came in pieces (Fig. 18c)               success
//   too long / too short  the line, projected on T, covers less than minCoverage
//               of T, or runs past either end of T by more than maxOverhang_mm     success
//   correct     otherwise                                                          success
// A pipeline that keeps only the longest piece of a broken stem shows as too short, not
// intermittent; both are successes, as the paper counts them.
// Tool code: may allocate.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "tools/evaluate/statistics.hpp"
#include "tools/evaluate/targets_file.hpp"
#include "tools/evaluate/truth.hpp"

namespace pickline {

struct CloseShotOptions {
    // A clamp-and-cut end effector centred on P closes on the stem when P is within its jaw's
    // half opening; 10 mm is the stem's own thickness (2.4-5 mm) plus the hand-eye error at close
    // range (under 6 mm, Table 1, 2.2 mm mean at 400 mm). Evaluator choice.
    double maxPickDistance_mm = 10.0;
    // The point + line model lifts the 2D line at one reference depth, so a stem leaning 15-20
    // degrees towards the camera reads level; the jaws still take a stem turned by 25 degrees.
    // Evaluator choice.
    double maxAngle_deg = 25.0;
    // "Too short": the line covers less than this share of the true visible stem.
    double minCoverage = 0.6;
    // "Too long": the line runs past an end of the true stem by more than this.
    double maxOverhang_mm = 5.0;
};

enum class CloseShotCategory : std::uint8_t { kCorrect, kTooLongOrShort, kIntermittent, kOffset, kNotFound };
inline constexpr int kCloseShotCategories = 5;
const char* closeShotCategoryName(CloseShotCategory c) noexcept;  // "correct", "too_long_or_short", ...
bool closeShotSuccess(CloseShotCategory c) noexcept;

struct CloseShotResult {
    std::int64_t frame = 0;
    CloseShotCategory category = CloseShotCategory::kNotFound;
    std::int64_t bunchId = 0;
    std::int64_t stemId = 0;
    std::optional<std::int64_t> mainForkId;
    std::optional<std::int64_t> predictionId;
    std::optional<double> angle_deg;           // when a line was found
    std::optional<double> pickDistance_mm;     // P to the true segment
    std::optional<double> coverage;            // share of T the line covers
    std::optional<double> overhang_mm;         // how far past T's ends it runs (the larger side)
};

struct CloseShotReport {
    CloseShotOptions options;
    std::size_t scored = 0;        // frames with a bunch and its stem in the truth
    std::size_t withoutStem = 0;   // truth frames without one (not scored)
    std::size_t hiddenStem = 0;    // scored frames whose true stem has visible_px 0
    std::size_t counts[kCloseShotCategories] = {};
    std::size_t successes = 0;
    Summary angle_deg;             // over frames with a line
    Summary pickDistance_mm;
    std::vector<CloseShotResult> results;

    double successRate() const;    // successes / scored; NaN without frames
    std::size_t count(CloseShotCategory c) const { return counts[static_cast<int>(c)]; }
};

class CloseShotScorer {
public:
    explicit CloseShotScorer(const CloseShotOptions& options) : options_(options) {}
    // `predicted` null for a frame that failed or has no targets line.
    void addFrame(const TruthFrame& truth, const TargetsFrame* predicted);
    CloseShotReport report() const;

private:
    CloseShotOptions options_;
    std::size_t withoutStem_ = 0;
    std::size_t hiddenStem_ = 0;
    std::vector<CloseShotResult> results_;
};

}  // namespace pickline
