// Revised DBSCAN with adaptive parameters (litchi paper Sec. II-B-3, after its ref. [48]).
//
// For K = 1 .. min(maxK, n - 1):
//   Eps_K    = mean over points of the distance to the K-th nearest other point (K-ANN, eq. 4,
//              computed with the grid's k-NN instead of the n x n distance matrix; the per-point
//              distances are float32 sqrt of squaredDistance, summed in double in point order);
//   MinPts_K = mean over points of the number of points within Eps_K (eq. 5), rounded to the
//              nearest integer (halves up), counting the point itself when core.countSelf;
//   DBSCAN(Eps_K, MinPts_K) and its cluster count.
// The first run of `stableRunLength` consecutive K with the same cluster count (at least
// `minStableClusters`) is the stable run; the chosen K is the largest K of that run (the run goes
// on while the count stays the same), as the paper picks K = 52 from N = 8 over K = 33..52.
//
// Neighbour counts and DBSCAN expansion reuse each point's sorted list of its nearest distances:
// when the list's last distance exceeds Eps_K the list holds the whole neighbourhood. Only the
// other points need a radius query, through a grid rebuilt with cell = Eps_K (built once per K and
// only when some point needs it). The lists are first made `firstListLength` long, which covers
// the K that most clouds stop at; the first K beyond it has them made again maxK long (the same
// distances, so the same Eps and counts). Results equal a brute-force evaluation bit for bit.
//
// No stable run: status kNoStableRun, and the fallback is the longest run of equal counts of at
// least minStableClusters (the earliest of equally long runs), at its largest K. No K gives a
// cluster: kNoClusters, every point noise. Fewer than 2 points: kTooFewPoints, every point noise.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "algorithms/clustering/dbscan.hpp"
#include "algorithms/clustering/grid_index.hpp"
#include "algorithms/core/arena.hpp"
#include "algorithms/core/error.hpp"
#include "algorithms/core/point_cloud.hpp"

namespace pickline::clustering {

struct AdaptiveDbscanParams {
    // Largest K tried. The paper's example settles at K = 33..52; 100 leaves room for denser
    // skeletons while the cost (and the n x maxK neighbour lists) stays linear in it.
    std::uint32_t maxK = 100;
    std::uint32_t stableRunLength = 5;  // litchi paper Sec. II-B-3: "the same five times in a row"
    std::uint32_t minStableClusters = 1;  // a run of "no cluster at all" is not a result
    CoreDefinition core{};                // litchi paper Sec. II-B-3: count > MinPts
    // Cell of the k-NN grid: speed only, results do not depend on it. About the K-th neighbour
    // distance at mid K for skeletons of 0.5-1.2 m at Kinect v2 resolution.
    float knnCellSize_mm = 40.0f;
    // Length of the first neighbour lists (speed only, results do not depend on it): the k-NN
    // search costs about its length, and the adaptive loop rarely gets past K 48 on litchi
    // skeletons of Kinect v2 frames. 0: the lists are maxK long from the start.
    std::uint32_t firstListLength = 48;
    // Evaluate every K up to maxK for the table instead of stopping when the stable run ends.
    bool evaluateAllK = false;
    std::size_t maxPoints = 8192;  // capacity: largest cloud
};

enum class AdaptiveStatus : std::uint8_t {
    kStable,        // a stable run was found
    kNoStableRun,   // fallback: the longest run
    kNoClusters,    // no K gave a cluster; all noise
    kTooFewPoints,  // fewer than 2 points; all noise
};

const char* adaptiveStatusName(AdaptiveStatus status) noexcept;

// One row of the K table (index K - 1).
struct AdaptiveKEntry {
    double eps_mm = 0.0;          // Eps_K, mean K-th NN distance
    double meanNeighbours = 0.0;  // eq. 5 before rounding
    std::uint32_t minPts = 0;     // MinPts_K
    std::uint32_t clusterCount = 0;
    std::uint32_t corePoints = 0;
    std::uint32_t radiusQueries = 0;  // points whose list was too short (needed the grid)
};

struct AdaptiveDbscanResult {
    AdaptiveStatus status = AdaptiveStatus::kTooFewPoints;
    std::uint32_t chosenK = 0;
    double eps_mm = 0.0;
    std::uint32_t minPts = 0;
    std::uint32_t clusterCount = 0;
    std::uint32_t noisePoints = 0;
    std::uint32_t runFirstK = 0;  // the run the choice comes from
    std::uint32_t runLastK = 0;
    std::uint32_t evaluatedK = 0;                // rows of `table` filled: K = 1 .. evaluatedK
    std::span<const AdaptiveKEntry> table;       // this object's memory, valid until next process()
};

class AdaptiveDbscan {
public:
    // Validates the parameters and carves every buffer (n x maxK neighbour lists included).
    Status configure(const AdaptiveDbscanParams& params, Arena& arena) noexcept;

    // Clusters `cloud`, writing cluster id or kNoise per point into labels (>= cloud.size()).
    Expected<AdaptiveDbscanResult> process(const PointCloud& cloud,
                                           std::span<std::int32_t> labels) noexcept;

    const AdaptiveDbscanParams& params() const noexcept { return params_; }

private:
    Status computeNeighbourLists(const PointCloud& cloud, std::uint32_t length) noexcept;
    Expected<AdaptiveKEntry> evaluateK(const PointCloud& cloud, std::uint32_t k,
                                       std::int32_t* labels) noexcept;
    bool listComplete(std::size_t i, float eps2) const noexcept;

    AdaptiveDbscanParams params_{};
    GridIndex grid_;
    std::size_t n_ = 0;
    std::uint32_t kEff_ = 0;
    std::uint32_t listLength_ = 0;         // entries of each list made so far, <= kEff_
    std::span<float> knnD2_;               // n x maxK (listLength_ used), row i ascending
    std::span<std::uint32_t> knnIndex_;    // matching indices
    std::span<double> epsSum_;             // per K
    std::span<std::uint32_t> counts_;
    std::span<std::uint8_t> core_;
    std::span<std::uint32_t> queue_;
    std::span<std::int32_t> work_;
    std::span<AdaptiveKEntry> table_;
};

}  // namespace pickline::clustering
