#include "algorithms/registration/skeleton_points.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace pickline::registration {

namespace {

constexpr int kUndistortIterations = 8;
constexpr std::uint32_t kStampLimit = 0xF0000000u;

}  // namespace

Status SkeletonPoints::configure(const SkeletonPointsParams& params, const CameraModel& colour,
                                 int gridScale, const RigidTransform& colourFromDepth, int maxWidth,
                                 int maxHeight, Arena& arena) noexcept {
    PICKLINE_TRY(colour.validate("skeleton points: colour camera"));
    PICKLINE_TRY(colourFromDepth.validate("skeleton points: colourFromDepth"));
    if (params.searchRadius < 0 || !(params.spacing_mm >= 0.0f) || !(params.outlier_mm > 0.0f) ||
        params.fitRounds < 0 || params.fitRounds > 16) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange,
                             "skeleton points: searchRadius %d and spacing_mm %g must be >= 0, "
                             "outlier_mm %g positive, fitRounds %d 0..16",
                             params.searchRadius, static_cast<double>(params.spacing_mm),
                             static_cast<double>(params.outlier_mm), params.fitRounds);
    }
    if (params.fruitRadius < 0) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange, "skeleton points: fruitRadius %d must be >= 0",
                             params.fruitRadius);
    }
    if (params.maxRegionCells < 1) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange, "skeleton points: maxRegionCells must be positive");
    }
    if (gridScale < 1 || maxWidth <= 0 || maxHeight <= 0) {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument,
                             "skeleton points: grid scale %d and size %dx%d must be positive",
                             gridScale, maxWidth, maxHeight);
    }
    params_ = params;
    scale_ = gridScale;
    maxWidth_ = maxWidth;
    maxHeight_ = maxHeight;
    const Intrinsics& c = colour.intrinsics;
    fx_ = c.fx;
    fy_ = c.fy;
    cx_ = c.cx;
    cy_ = c.cy;
    for (int i = 0; i < 5; ++i) dist_[i] = c.distortion[static_cast<std::size_t>(i)];
    distorted_ = c.hasDistortion();
    for (int i = 0; i < 9; ++i) r_[i] = colourFromDepth.rotation(i / 3, i % 3);
    for (int i = 0; i < 3; ++i) t_[i] = colourFromDepth.translation_mm(i);
    const auto cells = static_cast<std::size_t>(maxWidth) * static_cast<std::size_t>(maxHeight);
    const std::size_t region = std::min<std::size_t>(cells, params.maxRegionCells);
    auto stamp = arena.allocate<std::uint32_t>(cells, "skeleton_points.stamps");
    if (!stamp) return std::unexpected(stamp.error());
    stamp_ = *stamp;
    auto queue = arena.allocate<std::uint32_t>(region, "skeleton_points.queue");
    if (!queue) return std::unexpected(queue.error());
    queue_ = *queue;
    auto hops = arena.allocate<std::uint32_t>(region, "skeleton_points.hops");
    if (!hops) return std::unexpected(hops.error());
    hops_ = *hops;
    auto seedS = arena.allocate<double>(region, "skeleton_points.seed_hops");
    if (!seedS) return std::unexpected(seedS.error());
    seedS_ = *seedS;
    auto seedZ = arena.allocate<double>(region, "skeleton_points.seed_z");
    if (!seedZ) return std::unexpected(seedZ.error());
    seedZ_ = *seedZ;
    auto seedCell = arena.allocate<std::uint32_t>(region, "skeleton_points.seed_cell");
    if (!seedCell) return std::unexpected(seedCell.error());
    seedCell_ = *seedCell;
    auto seedR2 = arena.allocate<std::int32_t>(region, "skeleton_points.seed_r2");
    if (!seedR2) return std::unexpected(seedR2.error());
    seedR2_ = *seedR2;
    auto seedOf = arena.allocate<std::uint32_t>(cells, "skeleton_points.seed_of");
    if (!seedOf) return std::unexpected(seedOf.error());
    seedOf_ = *seedOf;
    auto used = arena.allocate<std::uint8_t>(region, "skeleton_points.seed_used");
    if (!used) return std::unexpected(used.error());
    seedUsed_ = *used;
    auto sorted = arena.allocate<double>(region, "skeleton_points.median_scratch");
    if (!sorted) return std::unexpected(sorted.error());
    sorted_ = *sorted;
    if (!arena.isSizing()) {
        std::fill(stamp_.begin(), stamp_.end(), 0u);
        std::fill(seedOf_.begin(), seedOf_.end(), 0u);
    }
    stampValue_ = 0;
    return {};
}

// Breadth-first over the 8-connected skeleton from `start`; fills queue_ and hops_, returns the
// count; `farthest` is the last cell reached (largest hop count). within == 0: cells not yet
// taken this frame (up to the capacity; `full` when some were left); else only the cells of the
// earlier search stamped `within`.
std::uint32_t SkeletonPoints::search(std::uint32_t start, std::uint32_t stamp, std::uint32_t within,
                                     std::uint32_t& farthest, bool& full) noexcept {
    const auto capacity = static_cast<std::uint32_t>(queue_.size());
    full = false;
    static constexpr int kDx[8] = {-1, 0, 1, -1, 1, -1, 0, 1};
    static constexpr int kDy[8] = {-1, -1, -1, 0, 0, 1, 1, 1};
    std::uint32_t head = 0;
    std::uint32_t tail = 0;
    queue_[tail] = start;
    hops_[tail] = 0;
    ++tail;
    stamp_[start] = stamp;
    const auto w = static_cast<std::uint32_t>(width_);
    while (head < tail) {
        const std::uint32_t cell = queue_[head];
        const std::uint32_t h = hops_[head];
        ++head;
        const int x = static_cast<int>(cell % w);
        const int y = static_cast<int>(cell / w);
        for (int k = 0; k < 8; ++k) {
            const int nx = x + kDx[k];
            const int ny = y + kDy[k];
            if (nx < 0 || ny < 0 || nx >= width_ || ny >= height_) continue;
            const auto n = static_cast<std::uint32_t>(ny) * w + static_cast<std::uint32_t>(nx);
            if (mask_[n] == 0 || stamp_[n] == stamp) continue;
            if (within == 0 ? stamp_[n] > frameBase_ : stamp_[n] != within) continue;
            if (tail == capacity) {  // left for a later search from the raster scan
                full = true;
                continue;
            }
            stamp_[n] = stamp;
            queue_[tail] = n;
            hops_[tail] = h + 1;
            ++tail;
        }
    }
    farthest = queue_[tail - 1];
    return tail;
}

// Normalised colour-camera ray (x / z, y / z) through the centre of grid cell (gx, gy).
void SkeletonPoints::rayAt(int gx, int gy, double& rx, double& ry) const noexcept {
    const double half = 0.5 * static_cast<double>(scale_ - 1);
    const double u = static_cast<double>(gx * scale_) + half;
    const double v = static_cast<double>(gy * scale_) + half;
    const double xd = (u - cx_) / fx_;
    const double yd = (v - cy_) / fy_;
    double x = xd, y = yd;
    if (distorted_) {
        // Brown-Conrady (k1, k2, p1, p2, k3) inverted by fixed-point iteration.
        for (int i = 0; i < kUndistortIterations; ++i) {
            const double r2 = x * x + y * y;
            const double radial = 1.0 + r2 * (dist_[0] + r2 * (dist_[1] + r2 * dist_[4]));
            const double tx = 2.0 * dist_[2] * x * y + dist_[3] * (r2 + 2.0 * x * x);
            const double ty = dist_[2] * (r2 + 2.0 * y * y) + 2.0 * dist_[3] * x * y;
            x = (xd - tx) / radial;
            y = (yd - ty) / radial;
        }
    }
    rx = x;
    ry = y;
}

// Depth along the path z(s) = a + b s from seeds 0 .. count-1 (see the header).
bool SkeletonPoints::fitDepth(std::uint32_t count, double& a, double& b,
                              SkeletonPointsStats& stats) noexcept {
    if (count == 0) return false;
    for (std::uint32_t i = 0; i < count; ++i) seedUsed_[i] = 1;
    std::uint32_t dropped = 0;
    for (int round = 0; round <= params_.fitRounds; ++round) {
        if (round > 0) {
            // Tolerance: outlier_mm, or three times the median residual when that is larger (a
            // first fit pulled by far seeds), so the band shrinks onto the twig round by round.
            for (std::uint32_t i = 0; i < count; ++i) sorted_[i] = std::fabs(seedZ_[i] - (a + b * seedS_[i]));
            std::nth_element(sorted_.begin(), sorted_.begin() + count / 2, sorted_.begin() + count);
            const double tolerance = std::max(static_cast<double>(params_.outlier_mm), 3.0 * sorted_[count / 2]);
            dropped = 0;
            for (std::uint32_t i = 0; i < count; ++i) {
                const bool in = std::fabs(seedZ_[i] - (a + b * seedS_[i])) <= tolerance;
                seedUsed_[i] = in ? 1 : 0;
                dropped += in ? 0u : 1u;
            }
        }
        double n = 0.0, sS = 0.0, sZ = 0.0;
        double sMin = 0.0, sMax = 0.0;
        for (std::uint32_t i = 0; i < count; ++i) {
            if (seedUsed_[i] == 0) continue;
            if (n == 0.0) sMin = sMax = seedS_[i];
            sMin = std::min(sMin, seedS_[i]);
            sMax = std::max(sMax, seedS_[i]);
            n += 1.0;
            sS += seedS_[i];
            sZ += seedZ_[i];
        }
        if (n == 0.0) break;  // keep the previous fit
        const double mS = sS / n;
        const double mZ = sZ / n;
        if (n < static_cast<double>(params_.minSeeds) ||
            sMax - sMin < static_cast<double>(params_.minSlopeSpan)) {
            // Too few or too close for a slope: flat at the median of the seeds in use.
            std::uint32_t m = 0;
            for (std::uint32_t i = 0; i < count; ++i) {
                if (seedUsed_[i] != 0) sorted_[m++] = seedZ_[i];
            }
            std::sort(sorted_.begin(), sorted_.begin() + m);
            a = m % 2 == 1 ? sorted_[m / 2] : 0.5 * (sorted_[m / 2 - 1] + sorted_[m / 2]);
            b = 0.0;
            continue;
        }
        double cSS = 0.0, cSZ = 0.0;
        for (std::uint32_t i = 0; i < count; ++i) {
            if (seedUsed_[i] == 0) continue;
            const double ds = seedS_[i] - mS;
            cSS += ds * ds;
            cSZ += ds * (seedZ_[i] - mZ);
        }
        b = cSS > 0.0 ? cSZ / cSS : 0.0;
        a = mZ - b * mS;
    }
    stats.seedsDropped += dropped;
    return true;
}

// Seeds of the region in queue_[0 .. size) from samples on `label` within `radius` cells (see
// process()); returns their count.
std::uint32_t SkeletonPoints::collectSeeds(const ColourGridRegistration& grid, const XyzPlanes& xyz,
                                           std::uint32_t size, int radius, std::uint8_t label) noexcept {
    const auto w = static_cast<std::uint32_t>(width_);
    const float* xs = xyz.x_mm.data();
    const float* ys = xyz.y_mm.data();
    const float* zs = xyz.z_mm.data();
    std::uint32_t seeds = 0;
    for (std::uint32_t i = 0; i < size; ++i) {
        const std::uint32_t cell = queue_[i];
        const int x = static_cast<int>(cell % w);
        const int y = static_cast<int>(cell / w);
        const std::uint32_t at = grid.lookupCell(x, y, radius, label);
        if (at == ColourGridRegistration::kNoSample) continue;
        const int dx = static_cast<int>(at % w) - x;
        const int dy = static_cast<int>(at / w) - y;
        const int r2 = dx * dx + dy * dy;
        const std::uint32_t known = seedOf_[at];
        if (known != 0) {
            if (r2 < seedR2_[known - 1]) {
                seedR2_[known - 1] = r2;
                seedS_[known - 1] = static_cast<double>(hops_[i]);
            }
            continue;
        }
        const std::uint32_t sample = grid.sampleInCell(at);
        const double px = xs[sample], py = ys[sample], pz = zs[sample];
        seedS_[seeds] = static_cast<double>(hops_[i]);
        seedZ_[seeds] = r_[6] * px + r_[7] * py + r_[8] * pz + t_[2];
        seedCell_[seeds] = at;
        seedR2_[seeds] = r2;
        ++seeds;
        seedOf_[at] = seeds;
    }
    for (std::uint32_t k = 0; k < seeds; ++k) seedOf_[seedCell_[k]] = 0;
    return seeds;
}

Expected<SkeletonPointsStats> SkeletonPoints::process(ConstLabelView skeleton,
                                                      const ColourGridRegistration& grid,
                                                      const XyzPlanes& xyz,
                                                      PointCloud& cloud) noexcept {
    if (skeleton.width() > maxWidth_ || skeleton.height() > maxHeight_ || skeleton.empty()) {
        return PICKLINE_FAIL(ErrorCode::kCapacity,
                             "skeleton points: skeleton %dx%d beyond the configured %dx%d",
                             skeleton.width(), skeleton.height(), maxWidth_, maxHeight_);
    }
    PICKLINE_TRY(checkSize(skeleton, grid.width(), grid.height(), "skeleton points: skeleton"));
    if (skeleton.strideBytes() != static_cast<std::size_t>(skeleton.width())) {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument,
                             "skeleton points: the skeleton must be packed (stride %zu, width %d)",
                             skeleton.strideBytes(), skeleton.width());
    }
    width_ = skeleton.width();
    height_ = skeleton.height();
    mask_ = skeleton.row(0);
    const auto cells = static_cast<std::uint32_t>(width_ * height_);
    if (stampValue_ > kStampLimit) {
        std::fill(stamp_.begin(), stamp_.end(), 0u);
        stampValue_ = 0;
    }
    frameBase_ = stampValue_;
    cloud.clear();
    SkeletonPointsStats stats;
    const double gridFx = fx_ / static_cast<double>(scale_);
    const double spacing = static_cast<double>(params_.spacing_mm);
    const auto w = static_cast<std::uint32_t>(width_);
    for (std::uint32_t start = 0; start < cells; ++start) {
        if (start + 8 <= cells) {  // skeletons are sparse: skip background eight cells at a time
            std::uint64_t chunk;
            std::memcpy(&chunk, mask_ + start, sizeof chunk);
            if (chunk == 0) {
                start += 7;
                continue;
            }
        }
        if (mask_[start] == 0 || stamp_[start] > frameBase_) continue;
        ++stats.regions;
        std::uint32_t end = start;
        bool full = false;
        const std::uint32_t first = ++stampValue_;
        (void)search(start, first, 0, end, full);
        std::uint32_t last = end;
        bool fullAgain = false;
        // Again from that end over the same cells: hop counts along the path.
        const std::uint32_t size = search(end, ++stampValue_, first, last, fullAgain);
        stats.maskPixels += size;
        if (full) ++stats.regionsSplit;
        // Seeds: one per sample found, at its nearest skeleton cell; samples on twig first, else
        // samples on the fruit the twig bears.
        std::uint32_t seeds = collectSeeds(grid, xyz, size, params_.searchRadius, params_.twigLabel);
        if (seeds == 0 && params_.fruitRadius > 0) {
            seeds = collectSeeds(grid, xyz, size, params_.fruitRadius, params_.fruitLabel);
            if (seeds > 0) ++stats.regionsFruitDepth;
        }
        stats.seeds += seeds;
        double a = 0.0, b = 0.0;
        if (!fitDepth(seeds, a, b, stats)) {
            ++stats.regionsNoDepth;
            continue;
        }
        const double pathHops = static_cast<double>(hops_[size - 1]);
        const double midZ = a + b * 0.5 * pathHops;
        if (pathHops * midZ / gridFx < static_cast<double>(params_.minPathLength_mm)) {
            ++stats.regionsShort;
            continue;
        }
        std::int64_t lastBucket = -1;
        for (std::uint32_t i = 0; i < size; ++i) {
            const double z = a + b * static_cast<double>(hops_[i]);
            if (!(z > 0.0)) continue;
            if (spacing > 0.0) {
                const auto bucket = static_cast<std::int64_t>(
                    std::floor(static_cast<double>(hops_[i]) * z / gridFx / spacing));
                if (bucket == lastBucket) continue;
                lastBucket = bucket;
            }
            const std::uint32_t cell = queue_[i];
            double rx = 0.0, ry = 0.0;
            rayAt(static_cast<int>(cell % w), static_cast<int>(cell / w), rx, ry);
            // Colour frame to depth frame: p_d = R^T (p_c - t).
            const double qx = rx * z - t_[0];
            const double qy = ry * z - t_[1];
            const double qz = z - t_[2];
            const double dx = r_[0] * qx + r_[3] * qy + r_[6] * qz;
            const double dy = r_[1] * qx + r_[4] * qy + r_[7] * qz;
            const double dz = r_[2] * qx + r_[5] * qy + r_[8] * qz;
            if (cloud.push(static_cast<float>(dx), static_cast<float>(dy), static_cast<float>(dz), cell)) {
                ++stats.added;
            } else {
                ++stats.overflow;
            }
        }
    }
    return stats;
}

}  // namespace pickline::registration
