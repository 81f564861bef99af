#include "algorithms/morphology/thick_branch_removal.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace pickline::morphology {

namespace {

constexpr std::uint16_t kStraight = 3;  // chamfer 3-4: thirds of a pixel
constexpr std::uint16_t kDiagonal = 4;
// "Not reached yet": above every finite distance (at most 3 * 8192 on the largest map) and low
// enough that kFar + kDiagonal fits 16 bits, so the split passes add and compare in uint16 lanes.
constexpr std::uint16_t kFar = 0xFFFF - kDiagonal;

inline std::uint16_t minPlus(std::uint16_t a, std::uint16_t b, std::uint16_t w) noexcept {
    const std::uint32_t bw = static_cast<std::uint32_t>(b) + w;
    return static_cast<std::uint16_t>(std::min<std::uint32_t>(a, bw));
}

// Four consecutive values all zero (one 64-bit load): the scans skip background this way.
inline bool zeroQuad(const std::uint16_t* p) noexcept {
    std::uint64_t v;
    std::memcpy(&v, p, sizeof v);
    return v == 0;
}

// d[x] = min(d[x], o[x] + 3, o[x -/+ 1] + 4) where d[x] != 0: uint16 throughout (values <= kFar,
// so nothing wraps), eight or more lanes a vector.
inline void verticalMin(std::uint16_t* d, const std::uint16_t* o, int w) noexcept {
    for (int x = 0; x < w; ++x) {
        const auto side = static_cast<std::uint16_t>(std::min(o[x - 1], o[x + 1]) + kDiagonal);
        const auto a = std::min(static_cast<std::uint16_t>(o[x] + kStraight), side);
        const std::uint16_t v = std::min(d[x], a);
        d[x] = d[x] == 0 ? std::uint16_t{0} : v;
    }
}

// v - w, or 0 when v <= w: the saturating subtraction of the vector units.
inline std::uint16_t minusOrZero(std::uint16_t v, std::uint16_t w) noexcept {
    return v > w ? static_cast<std::uint16_t>(v - w) : std::uint16_t{0};
}

// Eight consecutive values all below t (t >= 1): no core candidate among them (uint16 lanes).
using U16x8 = std::uint16_t __attribute__((vector_size(16)));
inline bool allBelow(const std::uint16_t* p, U16x8 t) noexcept {
    U16x8 v;
    std::memcpy(&v, p, sizeof v);
    const auto m = v >= t;
    std::uint64_t half[2];
    std::memcpy(half, &m, sizeof half);
    return (half[0] | half[1]) == 0;
}

inline std::uint16_t maxMinus(std::uint16_t a, std::uint16_t b, std::uint16_t w) noexcept {
    return b > w && b - w > a ? static_cast<std::uint16_t>(b - w) : a;
}

}  // namespace

Status ThickBranchRemoval::configure(const ThickBranchParams& params, float focal_px,
                                     int maxWidth, int maxHeight, Arena& arena) noexcept {
    if (!(params.coreHalfWidth_mm > 0.0f) || !(params.fallbackDepth_mm > 0.0f) ||
        !(params.farDepth_mm >= params.fallbackDepth_mm)) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange,
                             "thick branches: coreHalfWidth_mm %g and fallbackDepth_mm %g must be "
                             "positive, farDepth_mm %g at least the fallback",
                             static_cast<double>(params.coreHalfWidth_mm),
                             static_cast<double>(params.fallbackDepth_mm),
                             static_cast<double>(params.farDepth_mm));
    }
    if (params.marginPx < 0 || params.marginPx > 64) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange, "thick branches: marginPx %d must be 0..64",
                             params.marginPx);
    }
    if (!(focal_px > 0.0f) || maxWidth <= 0 || maxHeight <= 0 || maxWidth > 8192 ||
        maxHeight > 8192) {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument,
                             "thick branches: focal %g px and size %dx%d must be positive (<= 8192)",
                             static_cast<double>(focal_px), maxWidth, maxHeight);
    }
    params_ = params;
    focal_px_ = focal_px;
    maxWidth_ = maxWidth;
    maxHeight_ = maxHeight;
    const auto padded = static_cast<std::size_t>(maxWidth + 2) * static_cast<std::size_t>(maxHeight + 2);
    auto dist = arena.allocate<std::uint16_t>(padded, "thick_branches.distance");
    if (!dist) return std::unexpected(dist.error());
    dist_ = *dist;
    auto reach = arena.allocate<std::uint16_t>(padded, "thick_branches.reach");
    if (!reach) return std::unexpected(reach.error());
    reach_ = *reach;
    auto rowLo = arena.allocate<std::int32_t>(static_cast<std::size_t>(maxHeight), "thick_branches.row_lo");
    if (!rowLo) return std::unexpected(rowLo.error());
    rowLo_ = *rowLo;
    auto rowHi = arena.allocate<std::int32_t>(static_cast<std::size_t>(maxHeight), "thick_branches.row_hi");
    if (!rowHi) return std::unexpected(rowHi.error());
    rowHi_ = *rowHi;
    auto twigLo = arena.allocate<std::int32_t>(static_cast<std::size_t>(maxHeight), "thick_branches.twig_lo");
    if (!twigLo) return std::unexpected(twigLo.error());
    twigLo_ = *twigLo;
    auto twigHi = arena.allocate<std::int32_t>(static_cast<std::size_t>(maxHeight), "thick_branches.twig_hi");
    if (!twigHi) return std::unexpected(twigHi.error());
    twigHi_ = *twigHi;
    if (!arena.isSizing()) std::fill(reach_.begin(), reach_.end(), std::uint16_t{0});
    return {};
}

void ThickBranchRemoval::zeroFrameRows() noexcept {
    const auto s = static_cast<std::size_t>(stride_);
    std::fill_n(dist_.begin(), s, std::uint16_t{0});
    std::fill_n(dist_.begin() + static_cast<std::ptrdiff_t>(s * static_cast<std::size_t>(height_ + 1)), s,
                std::uint16_t{0});
}

// Every pixel of the distance plane is written here and its frame zeroed; the reach plane is all
// zero between frames (process() clears what it set), so neither is filled whole.
void ThickBranchRemoval::loadRow(ConstLabelView labels, int y) noexcept {
    const std::uint8_t twig = params_.twigLabel;
    const std::uint8_t* in = labels.row(y);
    std::uint16_t* d = dist_.data() + index(0, y);
    d[-1] = 0;
    d[width_] = 0;
    for (int x = 0; x < width_; ++x) d[x] = in[x] == twig ? kFar : std::uint16_t{0};
    // The row's twig columns [lo, hi]: the distance passes need look no further along it.
    int lo = 0, hi = width_ - 1;
    while (lo <= hi && (lo + 8 <= width_ ? zeroQuad(d + lo) && zeroQuad(d + lo + 4) : d[lo] == 0)) {
        lo += lo + 8 <= width_ ? 8 : 1;
    }
    while (hi >= lo && (hi >= 7 ? zeroQuad(d + hi - 3) && zeroQuad(d + hi - 7) : d[hi] == 0)) {
        hi -= hi >= 7 ? 8 : 1;
    }
    twigLo_[static_cast<std::size_t>(y)] = lo;
    twigHi_[static_cast<std::size_t>(y)] = hi;
}

void ThickBranchRemoval::load(ConstLabelView labels) noexcept {
    zeroFrameRows();
    for (int y = 0; y < height_; ++y) loadRow(labels, y);
}

void ThickBranchRemoval::distanceTransform() noexcept {
    const auto s = static_cast<std::ptrdiff_t>(stride_);
    for (int y = 0; y < height_; ++y) {
        std::uint16_t* d = dist_.data() + index(0, y);
        for (int x = 0; x < width_; ++x) {
            if (d[x] == 0) continue;
            std::uint16_t v = d[x];
            v = minPlus(v, d[x - 1], kStraight);
            v = minPlus(v, d[x - s], kStraight);
            v = minPlus(v, d[x - s - 1], kDiagonal);
            v = minPlus(v, d[x - s + 1], kDiagonal);
            d[x] = v;
        }
    }
    for (int y = height_ - 1; y >= 0; --y) {
        std::uint16_t* d = dist_.data() + index(0, y);
        for (int x = width_ - 1; x >= 0; --x) {
            if (d[x] == 0) continue;
            std::uint16_t v = d[x];
            v = minPlus(v, d[x + 1], kStraight);
            v = minPlus(v, d[x + s], kStraight);
            v = minPlus(v, d[x + s + 1], kDiagonal);
            v = minPlus(v, d[x + s - 1], kDiagonal);
            d[x] = v;
        }
    }
}

// Forward pass row y: first the previous row's three terms for every twig pixel (no dependency
// along the row), then the left neighbour's term in a scan; the backward pass mirrors it.
void ThickBranchRemoval::distanceRowForward(int y) noexcept {
    const int lo = twigLo_[static_cast<std::size_t>(y)];
    const int w = twigHi_[static_cast<std::size_t>(y)] + 1;
    if (lo >= w) return;
    std::uint16_t* d = dist_.data() + index(0, y);
    verticalMin(d + lo, d + lo - stride_, w - lo);
    // d[x] = min(d[x], d[x - 1] + 3), background (0) staying 0, is the running minimum
    // min over j <= x of d[j] + 3 (x - j) = min(d[j] - 3 j) + 3 x: one min a pixel, no branch.
    // d[lo - 1] is background (or the frame): the first term.
    // Eight background pixels in a row stay 0 and leave the minimum at the last one's term.
    std::int32_t m = static_cast<std::int32_t>(d[lo - 1]) - kStraight * (lo - 1);
    int x = lo;
    for (; x + 8 <= w; x += 8) {
        if (zeroQuad(d + x) && zeroQuad(d + x + 4)) {
            m = -kStraight * (x + 7);
            continue;
        }
        for (int i = x; i < x + 8; ++i) {
            m = std::min(m, static_cast<std::int32_t>(d[i]) - kStraight * i);
            d[i] = static_cast<std::uint16_t>(m + kStraight * i);
        }
    }
    for (; x < w; ++x) {
        m = std::min(m, static_cast<std::int32_t>(d[x]) - kStraight * x);
        d[x] = static_cast<std::uint16_t>(m + kStraight * x);
    }
}

void ThickBranchRemoval::distanceRowBackward(int y) noexcept {
    const int lo = twigLo_[static_cast<std::size_t>(y)];
    const int w = twigHi_[static_cast<std::size_t>(y)] + 1;
    if (lo >= w) return;
    std::uint16_t* d = dist_.data() + index(0, y);
    verticalMin(d + lo, d + lo + stride_, w - lo);
    // The mirror of the forward scan: min over j >= x of d[j] + 3 (j - x), from d[w] (background).
    std::int32_t m = static_cast<std::int32_t>(d[w]) + kStraight * w;
    int x = w - 1;
    for (; x - 7 >= lo; x -= 8) {
        if (zeroQuad(d + x - 3) && zeroQuad(d + x - 7)) {
            m = kStraight * (x - 7);
            continue;
        }
        for (int i = x; i > x - 8; --i) {
            m = std::min(m, static_cast<std::int32_t>(d[i]) + kStraight * i);
            d[i] = static_cast<std::uint16_t>(m - kStraight * i);
        }
    }
    for (; x >= lo; --x) {
        m = std::min(m, static_cast<std::int32_t>(d[x]) + kStraight * x);
        d[x] = static_cast<std::uint16_t>(m - kStraight * x);
    }
}

// The cores of row y (its distances final) seed its reach; rowLo_/rowHi_[y] get their columns.
// The depth a core test uses at (x, y): the lookup's, or the fallback where it has none.
float ThickBranchRemoval::depthOf(const DepthLookup& depth, int x, int y) noexcept {
    float z = 0.0f;
    if (depth.depthAt != nullptr) {
        z = depth.depthAt(depth.context, x, y);
        ++stats_.lookups;
    }
    return z > 0.0f ? z : params_.fallbackDepth_mm;
}

void ThickBranchRemoval::coresOfRow(int y, const DepthLookup& depth) noexcept {
    // d / 3 pixels * z / focal >= half-width  <=>  d * z >= 3 * half-width * focal.
    const float need = static_cast<float>(kStraight) * params_.coreHalfWidth_mm * focal_px_;
    const float farNeed = need / params_.farDepth_mm;  // smallest d that can be a core
    // The same bound as an integer: for integer d, float(d) < farNeed exactly when d < ceil(farNeed).
    const float bound = std::ceil(farNeed);
    const std::uint32_t dMin = bound < 1.0f ? 1u : bound > 65535.0f ? 65536u : static_cast<std::uint32_t>(bound);
    const auto lanesMin = static_cast<std::uint16_t>(std::min<std::uint32_t>(dMin, 0xFFFFu));
    const U16x8 threshold = {lanesMin, lanesMin, lanesMin, lanesMin, lanesMin, lanesMin, lanesMin, lanesMin};
    // A pixel wide enough at the nearest depth a lookup can give is a core whatever its depth.
    const float nearDepth = std::min(params_.nearDepth_mm, params_.fallbackDepth_mm);
    const auto margin = static_cast<std::uint32_t>(params_.marginPx) * kStraight;
    const std::uint16_t* d = dist_.data() + index(0, y);
    std::uint16_t* r = reach_.data() + index(0, y);
    int lo = width_, hi = -1;
    const int end = twigHi_[static_cast<std::size_t>(y)] + 1;
    for (int x = twigLo_[static_cast<std::size_t>(y)]; x < end; ++x) {
        if (dMin <= 0xFFFFu && x + 8 <= end && allBelow(d + x, threshold)) {  // most twig is thin
            x += 7;
            continue;
        }
        if (d[x] < dMin) continue;  // background (0) or too thin at any depth of the range
        const float dx = static_cast<float>(d[x]);
        if (!(nearDepth > 0.0f && dx * nearDepth >= need)) {
            const float z = depthOf(depth, x, y);
            if (dx * z < need) continue;
        }
        ++stats_.corePixels;
        r[x] = static_cast<std::uint16_t>(std::min<std::uint32_t>(d[x] + margin, 0xFFFEu));
        lo = std::min(lo, x);
        hi = x;
    }
    rowLo_[static_cast<std::size_t>(y)] = lo;
    rowHi_[static_cast<std::size_t>(y)] = hi;
}

// The plain form's cores, pixel by pixel as step 2 states it (every twig pixel wide enough at the
// far end looked up): the reference for coresOfRow's skips.
void ThickBranchRemoval::findCores(const DepthLookup& depth) noexcept {
    const float need = static_cast<float>(kStraight) * params_.coreHalfWidth_mm * focal_px_;
    const float farNeed = need / params_.farDepth_mm;
    const auto margin = static_cast<std::uint32_t>(params_.marginPx) * kStraight;
    for (int y = 0; y < height_; ++y) {
        const std::uint16_t* d = dist_.data() + index(0, y);
        std::uint16_t* r = reach_.data() + index(0, y);
        for (int x = 0; x < width_; ++x) {
            const float dx = static_cast<float>(d[x]);
            if (d[x] == 0 || dx < farNeed) continue;
            const float z = depthOf(depth, x, y);
            if (dx * z < need) continue;
            ++stats_.corePixels;
            r[x] = static_cast<std::uint16_t>(std::min<std::uint32_t>(d[x] + margin, 0xFFFEu));
        }
    }
}

void ThickBranchRemoval::reconstruct() noexcept {
    const auto s = static_cast<std::ptrdiff_t>(stride_);
    for (int y = 0; y < height_; ++y) {
        std::uint16_t* r = reach_.data() + index(0, y);
        for (int x = 0; x < width_; ++x) {
            std::uint16_t v = r[x];
            v = maxMinus(v, r[x - 1], kStraight);
            v = maxMinus(v, r[x - s], kStraight);
            v = maxMinus(v, r[x - s - 1], kDiagonal);
            v = maxMinus(v, r[x - s + 1], kDiagonal);
            r[x] = v;
        }
    }
    for (int y = height_ - 1; y >= 0; --y) {
        std::uint16_t* r = reach_.data() + index(0, y);
        for (int x = width_ - 1; x >= 0; --x) {
            std::uint16_t v = r[x];
            v = maxMinus(v, r[x + 1], kStraight);
            v = maxMinus(v, r[x + s], kStraight);
            v = maxMinus(v, r[x + s + 1], kDiagonal);
            v = maxMinus(v, r[x + s - 1], kDiagonal);
            r[x] = v;
        }
    }
}

// One row of a split reconstruction pass, from the finished row `from` (y - 1 going down, y + 1
// going up, whose range is [prevLo, prevHi]) over the columns the reach can have reached: the
// row's own range (its cores, or the earlier pass) and the neighbour's widened by one, then the
// scan along the row (rightwards going down, leftwards going up) while values last. Outside the
// ranges every value is 0 in both forms, so the result is the plain passes'.
void ThickBranchRemoval::reachRow(int y, int from, int& prevLo, int& prevHi) noexcept {
    const int w = width_;
    std::uint16_t* r = reach_.data() + index(0, y);
    const std::uint16_t* o = r + (from - y) * stride_;
    const auto row = static_cast<std::size_t>(y);
    int lo = rowLo_[row], hi = rowHi_[row];
    if (prevLo <= prevHi) {
        // max(r, o[x] - 3, o[x-1] - 4, o[x+1] - 4), each term only when positive: uint16 lanes.
        const int a = std::max(0, prevLo - 1), b = std::min(w - 1, prevHi + 1);
        for (int x = a; x <= b; ++x) {
            const std::uint16_t t = std::max(minusOrZero(o[x], kStraight),
                                             minusOrZero(std::max(o[x - 1], o[x + 1]), kDiagonal));
            r[x] = std::max(r[x], t);
        }
        lo = std::min(lo, a);
        hi = std::max(hi, b);
    }
    // Along the row, r[x] = max(r[x], r[x -/+ 1] - 3) (terms at or below 0 add nothing; r >= 0)
    // is the running maximum of r[j] - 3 |x - j|, i.e. max(r[j] + 3 j) - 3 x rightwards and
    // max(r[j] - 3 j) + 3 x leftwards: one max a pixel, no branch. Past the range the values are
    // 0 and the carry goes on while it is positive.
    // Eight zeros that no carry reaches stay 0 and only move the maximum to the last one's term.
    if (lo <= hi && from < y) {
        std::int32_t m = static_cast<std::int32_t>(r[lo]) + kStraight * lo;
        int x = lo + 1;
        for (; x + 7 <= hi; x += 8) {
            if (m <= kStraight * x && zeroQuad(r + x) && zeroQuad(r + x + 4)) {
                m = kStraight * (x + 7);
                continue;
            }
            for (int i = x; i < x + 8; ++i) {
                m = std::max(m, static_cast<std::int32_t>(r[i]) + kStraight * i);
                r[i] = static_cast<std::uint16_t>(m - kStraight * i);
            }
        }
        for (; x <= hi; ++x) {
            m = std::max(m, static_cast<std::int32_t>(r[x]) + kStraight * x);
            r[x] = static_cast<std::uint16_t>(m - kStraight * x);
        }
        for (; x < w && m - kStraight * x > 0; ++x) r[x] = static_cast<std::uint16_t>(m - kStraight * x);
        hi = x - 1;
    } else if (lo <= hi) {
        std::int32_t m = static_cast<std::int32_t>(r[hi]) - kStraight * hi;
        int x = hi - 1;
        for (; x - 7 >= lo; x -= 8) {
            if (m + kStraight * x <= 0 && zeroQuad(r + x - 3) && zeroQuad(r + x - 7)) {
                m = -kStraight * (x - 7);
                continue;
            }
            for (int i = x; i > x - 8; --i) {
                m = std::max(m, static_cast<std::int32_t>(r[i]) - kStraight * i);
                r[i] = static_cast<std::uint16_t>(m + kStraight * i);
            }
        }
        for (; x >= lo; --x) {
            m = std::max(m, static_cast<std::int32_t>(r[x]) - kStraight * x);
            r[x] = static_cast<std::uint16_t>(m + kStraight * x);
        }
        for (; x >= 0 && m + kStraight * x > 0; --x) r[x] = static_cast<std::uint16_t>(m + kStraight * x);
        lo = x + 1;
    }
    // Trimmed to the non-zero values, so that a range shrinks where the reach runs out.
    while (lo <= hi && r[lo] == 0) {
        if (lo + 4 <= hi && zeroQuad(r + lo)) {
            lo += 4;
        } else {
            ++lo;
        }
    }
    while (hi >= lo && r[hi] == 0) {
        if (hi - 4 >= lo && zeroQuad(r + hi - 3)) {
            hi -= 4;
        } else {
            --hi;
        }
    }
    if (lo > hi) {
        lo = w;
        hi = -1;
    }
    rowLo_[row] = lo;
    rowHi_[row] = hi;
    prevLo = lo;
    prevHi = hi;
}

// The labels of row y copied, twig pixels with reach removed inside the row's range.
void ThickBranchRemoval::outputRow(ConstLabelView labels, LabelView out, int y) noexcept {
    const std::uint8_t* in = labels.row(y);
    std::uint8_t* o = out.row(y);
    if (o != in) std::memcpy(o, in, static_cast<std::size_t>(width_));
    const std::uint16_t* r = reach_.data() + index(0, y);
    const int hi = rowHi_[static_cast<std::size_t>(y)];
    // Labels and the count in locals: the byte stores may alias the members.
    const std::uint8_t twig = params_.twigLabel, replace = params_.replaceLabel;
    std::uint32_t removedPixels = 0;
    for (int x = rowLo_[static_cast<std::size_t>(y)]; x <= hi; ++x) {
        const bool removed = o[x] == twig && r[x] > 0;
        removedPixels += removed ? 1u : 0u;
        o[x] = removed ? replace : o[x];
    }
    stats_.removedPixels += removedPixels;
}

void ThickBranchRemoval::clearReachRow(int y) noexcept {
    std::uint16_t* r = reach_.data() + index(0, y);
    const int lo = rowLo_[static_cast<std::size_t>(y)], hi = rowHi_[static_cast<std::size_t>(y)];
    if (lo <= hi) std::fill(r + lo, r + hi + 1, std::uint16_t{0});
}

// The split form in three sweeps over the rows, each row's steps while it is in cache: (1) load
// and the distance's forward pass, going down; (2) its backward pass, the row's cores (its
// distances are final then) and the reconstruction's upward pass, going up; (3) the downward
// pass, the output and the clearing of the reach, going down. The reconstruction runs its two
// passes upward first: with nothing in the way, both orders give every pixel the largest
// R(core) - chamfer distance (a best path can take its moves of either pass first).
void ThickBranchRemoval::processSplit(ConstLabelView labels, LabelView out,
                                      const DepthLookup& depth) noexcept {
    zeroFrameRows();
    for (int y = 0; y < height_; ++y) {
        loadRow(labels, y);
        distanceRowForward(y);
    }
    int lo = width_, hi = -1;
    for (int y = height_ - 1; y >= 0; --y) {
        distanceRowBackward(y);
        coresOfRow(y, depth);
        reachRow(y, y + 1, lo, hi);
    }
    lo = width_;
    hi = -1;
    for (int y = 0; y < height_; ++y) {
        reachRow(y, y - 1, lo, hi);
        outputRow(labels, out, y);
        if (y > 0) clearReachRow(y - 1);  // row y has read it
    }
    clearReachRow(height_ - 1);
}

Status ThickBranchRemoval::process(ConstLabelView labels, LabelView out,
                                   const DepthLookup& depth) noexcept {
    if (labels.width() > maxWidth_ || labels.height() > maxHeight_ || labels.empty()) {
        return PICKLINE_FAIL(ErrorCode::kCapacity,
                             "thick branches: label map %dx%d beyond the configured %dx%d",
                             labels.width(), labels.height(), maxWidth_, maxHeight_);
    }
    PICKLINE_TRY(checkSize(out, labels.width(), labels.height(), "thick branches: output"));
    width_ = labels.width();
    height_ = labels.height();
    stride_ = width_ + 2;
    stats_ = {};
    if (params_.splitPasses) {
        processSplit(labels, out, depth);
        return {};
    }
    load(labels);
    distanceTransform();
    findCores(depth);
    reconstruct();
    std::fill_n(rowLo_.begin(), height_, 0);
    std::fill_n(rowHi_.begin(), height_, width_ - 1);
    for (int y = 0; y < height_; ++y) {
        outputRow(labels, out, y);
        clearReachRow(y);
    }
    return {};
}

}  // namespace pickline::morphology
