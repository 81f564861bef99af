// 3D points of a skeleton drawn on the colour grid (registration/colour_grid_registration.hpp),
// with depth carried along each twig where the depth camera has none (litchi paper eq. 3 gives a
// point only where a depth pixel lands on the skeleton).
//
// Why: a time-of-flight camera loses most returns on a twig thinner than about 1.6 of its pixels
// (2-6 mm at 0.5-1.2 m on a Kinect V2), so only scattered skeleton cells find a depth sample on
// twig, mostly near the bunch, and a line fitted to them alone is short and leans. The twig's
// image is whole on the colour grid, though, and its depth changes smoothly along it. Per
// 8-connected skeleton region:
//
//  1. order: a breadth-first search from any cell finds the farthest cell (an end of the path);
//     a second one from there gives every cell its hop count `s` along the path;
//  2. seeds: each skeleton cell looks for the nearest depth sample on twig within `searchRadius`
//     cells (lookupCell() of the grid); a sample found so becomes one seed, at the hop count of the
//     skeleton cell nearest to it (ties: the first in search order), with its colour-frame z; a
//     region with none takes samples on fruit within `fruitRadius` cells the same way (a twig
//     whose depth the camera lost entirely, seen against the bunch it bears);
//  3. depth along the path: a least-squares line z(s) = a + b s through the seeds, refitted
//     `fitRounds` times without the seeds farther from the previous fit than outlier_mm or three
//     median residuals, whichever is larger (a sample of the leaf or fruit behind a twig cell);
//     with fewer than `minSeeds` seeds in use, or seeds spanning fewer than `minSlopeSpan` hops,
//     a flat z (their median); no seed: no points;
//  4. points: every cell on the colour ray through its centre (colour distortion undone by a fixed
//     number of iterations) at z(s), moved into the depth frame; along the search order a cell is
//     emitted when it starts a new `spacing_mm` stretch of path, so that twigs near and far give
//     points equally dense in millimetres (the adaptive DBSCAN's MinPts is one mean for the whole
//     cloud). Each point's pixel is its grid cell (row-major). A region whose path (hops from end
//     to end times the cell's size at the fitted depth) is shorter than minPathLength_mm is left
//     out.
//
// Arithmetic in double in a fixed order, float32 output: bit-identical on x86_64 and aarch64.
// configure() carves everything; process() never allocates.
#pragma once

#include <cstdint>
#include <span>

#include "algorithms/core/arena.hpp"
#include "algorithms/core/camera_model.hpp"
#include "algorithms/core/error.hpp"
#include "algorithms/core/image_view.hpp"
#include "algorithms/core/labels.hpp"
#include "algorithms/core/point_cloud.hpp"
#include "algorithms/core/rigid_transform.hpp"
#include "algorithms/registration/colour_grid_registration.hpp"
#include "algorithms/registration/xyz_planes.hpp"

namespace pickline::registration {

struct SkeletonPointsParams {
    // Cells searched around a skeleton cell for a depth sample on twig. 3 cells at scale 2 is about
    // one depth pixel's footprint (2.9 colour pixels) plus the calibration's misregistration.
    int searchRadius = 3;
    // Path length per emitted point, mm; about a cell at the far end of the working range.
    float spacing_mm = 2.0f;
    // A seed this far from the depth fit is dropped at the next round; a twig's depth varies by a
    // few mm across it, the ToF noise is 2-4 mm at 1 m, a leaf behind it tens of mm.
    float outlier_mm = 12.0f;
    int fitRounds = 4;
    std::uint32_t minSeeds = 3;     // seeds for a sloped depth fit
    std::uint32_t minSlopeSpan = 8;  // hops the seeds must span for a sloped fit
    // A region whose path is shorter than this gets no points: the fragments of fruit stalks
    // (pedicels, labelled twig) that fruits cut off around a bunch, which would bend the line of
    // the bunch's twig. 0 keeps every region. Pipeline choice.
    float minPathLength_mm = 0.0f;
    // Capacity: cells of one region taken in one search. A pruned region is one path of a few
    // hundred cells; a larger one is taken in pieces of this size (counted in regionsSplit).
    std::uint32_t maxRegionCells = 16384;
    std::uint8_t twigLabel = kLabelTwig;
    // A region without a sample on twig takes its seeds from samples on fruit within this many
    // cells (the bunch it bears, whose surface the ToF camera measures; its front is within a fruit
    // radius of the twig). 0: such a region gets no points. At most the grid's maxLookupRadius.
    int fruitRadius = 6;
    std::uint8_t fruitLabel = kLabelFruit;
};

struct SkeletonPointsStats {
    std::uint32_t maskPixels = 0;    // skeleton cells
    std::uint32_t regions = 0;       // 8-connected skeleton regions
    std::uint32_t regionsNoDepth = 0;  // regions without a seed: no points
    std::uint32_t regionsFruitDepth = 0;  // regions seeded from fruit samples
    std::uint32_t regionsShort = 0;    // regions shorter than minPathLength_mm: no points
    std::uint32_t regionsSplit = 0;    // searches that stopped at maxRegionCells
    std::uint32_t seeds = 0;         // cells with a depth sample on twig
    std::uint32_t seedsDropped = 0;  // seeds dropped as outliers in the last round
    std::uint32_t added = 0;         // points written
    std::uint32_t overflow = 0;      // points refused by a full cloud
};

class SkeletonPoints {
public:
    // maxWidth x maxHeight: the largest skeleton (the grid's size).
    Status configure(const SkeletonPointsParams& params, const CameraModel& colour, int gridScale,
                     const RigidTransform& colourFromDepth, int maxWidth, int maxHeight,
                     Arena& arena) noexcept;

    // skeleton: 0 / non-zero cells on `grid` (same size); xyz: the depth camera's XYZ planes the grid
    // was splatted from. Clears `cloud` and fills it.
    Expected<SkeletonPointsStats> process(ConstLabelView skeleton, const ColourGridRegistration& grid,
                                          const XyzPlanes& xyz, PointCloud& cloud) noexcept;

private:
    std::uint32_t search(std::uint32_t start, std::uint32_t stamp, std::uint32_t within,
                         std::uint32_t& farthest, bool& full) noexcept;
    void rayAt(int gx, int gy, double& rx, double& ry) const noexcept;
    std::uint32_t collectSeeds(const ColourGridRegistration& grid, const XyzPlanes& xyz,
                               std::uint32_t size, int radius, std::uint8_t label) noexcept;
    bool fitDepth(std::uint32_t count, double& a, double& b, SkeletonPointsStats& stats) noexcept;

    SkeletonPointsParams params_{};
    int scale_ = 1;
    int maxWidth_ = 0, maxHeight_ = 0;
    int width_ = 0, height_ = 0;
    double fx_ = 1.0, fy_ = 1.0, cx_ = 0.0, cy_ = 0.0;
    double dist_[5] = {};
    bool distorted_ = false;
    double r_[9] = {};  // colourFromDepth
    double t_[3] = {};
    const std::uint8_t* mask_ = nullptr;
    std::span<std::uint32_t> stamp_;   // per cell: search that reached it
    std::uint32_t stampValue_ = 0;
    std::uint32_t frameBase_ = 0;      // stamps above it were given this frame
    std::span<std::uint32_t> queue_;   // cells of one region in search order
    std::span<std::uint32_t> hops_;    // per queue entry: hops from the path's end
    std::span<double> seedS_;          // per seed: hops, colour z
    std::span<double> seedZ_;
    std::span<std::uint32_t> seedCell_;  // per seed: the grid cell of its sample
    std::span<std::int32_t> seedR2_;     // per seed: squared cells to its skeleton cell
    std::span<std::uint32_t> seedOf_;    // per grid cell: seed index + 1 of its sample, 0 = none
    std::span<std::uint8_t> seedUsed_;
    std::span<double> sorted_;         // scratch for the median
};

}  // namespace pickline::registration
