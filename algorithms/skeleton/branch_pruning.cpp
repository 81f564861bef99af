#include "algorithms/skeleton/branch_pruning.hpp"

#include <algorithm>
#include <array>
#include <cstring>

#include "algorithms/skeleton/neighbourhood.hpp"

namespace pickline::skeleton {

namespace {

// One neighbour of the branch point being pruned, with its RTO as the fraction low / high.
struct Ranked {
    int bit;
    std::uint32_t low;
    std::uint32_t high;
};

// RTO(a) < RTO(b), exactly; a fraction with high == 0 is 0.
bool smallerRatio(const Ranked& a, const Ranked& b) noexcept {
    const std::uint64_t aHigh = a.high == 0 ? 1 : a.high;
    const std::uint64_t bHigh = b.high == 0 ? 1 : b.high;
    return static_cast<std::uint64_t>(a.low) * bHigh < static_cast<std::uint64_t>(b.low) * aHigh;
}

}  // namespace

Status BranchPruning::configure(const BranchPruningParams& params, int maxWidth, int maxHeight,
                                Arena& arena) noexcept {
    if (params.scanOrder != PruningScanOrder::kColumnMajor &&
        params.scanOrder != PruningScanOrder::kRowMajor) {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument, "branch-pruning: unknown scan order %d",
                             static_cast<int>(params.scanOrder));
    }
    PICKLINE_TRY(image_.configure(maxWidth, maxHeight, arena, "branch-pruning.image"));
    const std::size_t pixels =
        static_cast<std::size_t>(maxWidth) * static_cast<std::size_t>(maxHeight);
    auto stamps = arena.allocate<std::uint32_t>(paddedCapacity(maxWidth, maxHeight),
                                                "branch-pruning.stamps");
    if (!stamps) return std::unexpected(stamps.error());
    auto stack = arena.allocate<std::uint32_t>(pixels, "branch-pruning.stack");
    if (!stack) return std::unexpected(stack.error());
    auto points = arena.allocate<std::uint32_t>(pixels, "branch-pruning.branch-points");
    if (!points) return std::unexpected(points.error());
    auto farQueue = arena.allocate<std::uint32_t>(pixels, "branch-pruning.far-queue");
    if (!farQueue) return std::unexpected(farQueue.error());
    auto regionOf = arena.allocate<std::uint32_t>(paddedCapacity(maxWidth, maxHeight),
                                                  "branch-pruning.region-of");
    if (!regionOf) return std::unexpected(regionOf.error());
    // At most one region per 2x2 block (regions do not touch).
    auto regionSize = arena.allocate<std::uint32_t>(
        static_cast<std::size_t>((maxWidth + 1) / 2) * static_cast<std::size_t>((maxHeight + 1) / 2),
        "branch-pruning.region-size");
    if (!regionSize) return std::unexpected(regionSize.error());
    auto ordered = arena.allocate<std::uint32_t>(pixels, "branch-pruning.ordered");
    if (!ordered) return std::unexpected(ordered.error());
    auto columns = arena.allocate<std::uint32_t>(static_cast<std::size_t>(maxWidth) + 1,
                                                 "branch-pruning.column-counts");
    if (!columns) return std::unexpected(columns.error());
    params_ = params;
    stamps_ = *stamps;
    stack_ = *stack;
    farQueue_ = *farQueue;
    regionOf_ = *regionOf;
    regionSize_ = *regionSize;
    branchPoints_ = *points;
    ordered_ = *ordered;
    columnCounts_ = *columns;
    stamp_ = 0;
    return {};
}

std::uint32_t BranchPruning::nextStamp() noexcept {
    if (++stamp_ == 0) {  // after 2^32 searches: forget every old stamp
        std::fill(stamps_.begin(), stamps_.end(), 0u);
        stamp_ = 1;
    }
    return stamp_;
}

std::uint32_t BranchPruning::flood(std::uint32_t seed, bool erase) noexcept {
    std::uint8_t* image = image_.data();
    if ((image[seed] & 1u) == 0 || stamps_[seed] == stamp_) return 0;
    const auto offsets = neighbourOffsets(image_.stride());
    ++stats_.floodFills;
    std::size_t top = 0;
    stack_[top++] = seed;
    stamps_[seed] = stamp_;
    std::uint32_t count = 0;
    while (top > 0) {
        const std::uint32_t x = stack_[--top];
        ++count;
        ++stats_.pixelsVisited;
        if (erase) image[x] = 0;
        for (const std::ptrdiff_t offset : offsets) {
            const auto n = static_cast<std::uint32_t>(static_cast<std::ptrdiff_t>(x) + offset);
            if ((image[n] & 1u) != 0 && stamps_[n] != stamp_) {
                stamps_[n] = stamp_;
                stack_[top++] = n;  // each pixel enters once per search: top <= region size
            }
        }
    }
    return count;
}

BranchPruning::Split BranchPruning::measureWhole(std::uint32_t p, std::uint32_t q) noexcept {
    const std::ptrdiff_t stride = image_.stride();
    const auto offsets = neighbourOffsets(stride);
    nextStamp();
    stamps_[q] = stamp_;  // q is "removed": the search from P cannot pass it
    Split split{flood(p, false), 0};
    const unsigned code = neighbourCode(image_.data() + q, stride);
    for (int k = 0; k < kNeighbourCount; ++k) {
        if (((code >> k) & 1u) == 0) continue;
        split.other += flood(
            static_cast<std::uint32_t>(static_cast<std::ptrdiff_t>(q) + offsets[static_cast<std::size_t>(k)]),
            false);
    }
    return split;
}

void BranchPruning::removeWhole(std::uint32_t p, std::uint32_t q, unsigned code) noexcept {
    const auto offsets = neighbourOffsets(image_.stride());
    nextStamp();
    stamps_[q] = stamp_;
    flood(p, false);  // stamps P's part
    for (int k = 0; k < kNeighbourCount; ++k) {
        if (((code >> k) & 1u) == 0) continue;
        stats_.pixelsRemoved += flood(
            static_cast<std::uint32_t>(static_cast<std::ptrdiff_t>(q) + offsets[static_cast<std::size_t>(k)]),
            true);
    }
}

std::uint32_t BranchPruning::expandSide(std::uint32_t* queue, std::uint32_t head,
                                        std::uint32_t& tail, std::uint32_t steps,
                                        std::uint32_t own, std::uint32_t other,
                                        std::uint32_t q, bool& met) noexcept {
    // Local copies keep head and tail in registers: stores to the stamps could alias them.
    const std::uint8_t* image = image_.data();
    std::uint32_t* stamps = stamps_.data();
    const auto offsets = neighbourOffsets(image_.stride());
    std::uint32_t t = tail;
    const std::uint32_t end = head + steps;
    while (head < t && head < end) {
        const std::uint32_t x = queue[head++];
        for (const std::ptrdiff_t offset : offsets) {
            const auto n = static_cast<std::uint32_t>(static_cast<std::ptrdiff_t>(x) + offset);
            if (n == q || (image[n] & 1u) == 0) continue;
            const std::uint32_t s = stamps[n];
            if (s == own) continue;
            if (s == other) {  // the two sides meet
                met = true;
                tail = t;
                return head;
            }
            stamps[n] = own;
            queue[t++] = n;  // each pixel enters once: the tail stays within the region
        }
    }
    tail = t;
    return head;
}

BranchPruning::Sides BranchPruning::lockStep(std::uint32_t p, std::uint32_t q,
                                             unsigned code) noexcept {
    const auto offsets = neighbourOffsets(image_.stride());
    ++stats_.floodFills;
    Sides sides;
    sides.ownStamp = nextStamp();
    sides.farStamp = nextStamp();
    // q's neighbours in P's ring group are P's side already; the other groups seed the far side.
    int pBit = 0;
    for (int k = 0; k < kNeighbourCount; ++k) {
        if (static_cast<std::ptrdiff_t>(q) + offsets[static_cast<std::size_t>(k)] ==
            static_cast<std::ptrdiff_t>(p)) {
            pBit = k;
        }
    }
    const unsigned ownGroup = kRingGroupOf[code][static_cast<std::size_t>(pBit)];
    for (int k = 0; k < kNeighbourCount; ++k) {
        if (((code >> k) & 1u) == 0) continue;
        const auto n = static_cast<std::uint32_t>(static_cast<std::ptrdiff_t>(q) +
                                                  offsets[static_cast<std::size_t>(k)]);
        if (((ownGroup >> k) & 1u) != 0) {
            stamps_[n] = sides.ownStamp;
            stack_[sides.ownTail++] = n;
        } else {
            stamps_[n] = sides.farStamp;
            farQueue_[sides.farTail++] = n;
        }
    }
    // Alternate a few pixels at a time; either side running dry ends the race.
    constexpr std::uint32_t kSteps = 4;
    bool met = false;
    const std::uint32_t visitedBefore = sides.ownHead + sides.farHead;
    while (sides.ownHead < sides.ownTail && sides.farHead < sides.farTail && !met) {
        sides.ownHead = expandSide(stack_.data(), sides.ownHead, sides.ownTail, kSteps,
                                   sides.ownStamp, sides.farStamp, q, met);
        if (met) break;
        sides.farHead = expandSide(farQueue_.data(), sides.farHead, sides.farTail, kSteps,
                                   sides.farStamp, sides.ownStamp, q, met);
    }
    stats_.pixelsVisited += sides.ownHead + sides.farHead - visitedBefore;
    if (met) {
        sides.met = true;
        ++stats_.searchesMet;
        return sides;
    }
    sides.ownDone = sides.ownHead == sides.ownTail;
    return sides;
}

BranchPruning::Split BranchPruning::measure(std::uint32_t p, std::uint32_t q) noexcept {
    if (!params_.boundedSearch) return measureWhole(p, q);
    const unsigned code = neighbourCode(image_.data() + q, image_.stride());
    const Sides sides = lockStep(p, q, code);
    if (sides.met) return measureWhole(p, q);
    const std::uint32_t rest = regionSize_[regionOf_[p]] - 1;  // the region without q
    if (sides.ownDone) return {sides.ownTail, rest - sides.ownTail};
    return {rest - sides.farTail, sides.farTail};
}

void BranchPruning::remove(std::uint32_t p, std::uint32_t q) noexcept {
    std::uint8_t* image = image_.data();
    const unsigned code = neighbourCode(image + q, image_.stride());
    const std::uint32_t before = stats_.pixelsRemoved;
    if (kRingGroupsTable[code] > 1) {  // else nothing hangs off q alone
        Sides sides = params_.boundedSearch ? lockStep(p, q, code) : Sides{.met = true};
        if (sides.met) {
            removeWhole(p, q, code);
        } else {
            // Finish the far side (it cannot meet P's any more), then erase it.
            bool met = false;
            const std::uint32_t farBefore = sides.farHead;
            sides.farHead = expandSide(farQueue_.data(), sides.farHead, sides.farTail,
                                       UINT32_MAX - sides.farHead, sides.farStamp,
                                       sides.ownStamp, q, met);
            stats_.pixelsVisited += sides.farHead - farBefore;
            for (std::uint32_t i = 0; i < sides.farTail; ++i) image[farQueue_[i]] = 0;
            stats_.pixelsRemoved += sides.farTail;
        }
    }
    image[q] = 0;
    ++stats_.pixelsRemoved;
    if (params_.boundedSearch) regionSize_[regionOf_[p]] -= stats_.pixelsRemoved - before;
}

void BranchPruning::labelRegion(std::uint32_t seed, std::uint32_t stamp) noexcept {
    const std::uint8_t* image = image_.data();
    const auto offsets = neighbourOffsets(image_.stride());
    std::uint32_t top = 0, count = 0;
    stack_[top++] = seed;
    stamps_[seed] = stamp;
    while (top > 0) {
        const std::uint32_t i = stack_[--top];
        regionOf_[i] = regionCount_;
        ++count;
        for (const std::ptrdiff_t offset : offsets) {
            const auto n = static_cast<std::uint32_t>(static_cast<std::ptrdiff_t>(i) + offset);
            if (image[n] != 0 && stamps_[n] != stamp) {
                stamps_[n] = stamp;
                stack_[top++] = n;
            }
        }
    }
    regionSize_[regionCount_++] = count;
}

void BranchPruning::pruneAt(std::uint32_t p) noexcept {
    const std::uint8_t* image = image_.data();
    const std::ptrdiff_t stride = image_.stride();
    const auto offsets = neighbourOffsets(stride);
    const unsigned code = neighbourCode(image + p, stride);
    const int sum = kNeighbourCountTable[code];
    if (sum <= 2) return;

    std::array<Ranked, kNeighbourCount> ranked{};
    int count = 0;
    const bool recordFirst = stats_.branchPoints == 0;
    for (const int bit : kBitsInFlagOrder) {
        if (((code >> bit) & 1u) == 0) continue;
        const auto q = static_cast<std::uint32_t>(static_cast<std::ptrdiff_t>(p) +
                                                  offsets[static_cast<std::size_t>(bit)]);
        Split split{0, 0};
        if (kRingGroupsTable[neighbourCode(image + q, stride)] > 1) split = measure(p, q);
        ranked[static_cast<std::size_t>(count++)] = {bit, std::min(split.own, split.other),
                                                     std::max(split.own, split.other)};
        if (recordFirst) {
            first_[firstCount_++] = {kFlagOfBit[static_cast<std::size_t>(bit)], split.own,
                                     split.other};
        }
    }
    // Stable insertion sort: by RTO, FLAG order among equals.
    for (int i = 1; i < count; ++i) {
        const Ranked item = ranked[static_cast<std::size_t>(i)];
        int j = i;
        while (j > 0 && smallerRatio(item, ranked[static_cast<std::size_t>(j - 1)])) {
            ranked[static_cast<std::size_t>(j)] = ranked[static_cast<std::size_t>(j - 1)];
            --j;
        }
        ranked[static_cast<std::size_t>(j)] = item;
    }
    for (int i = 0; i < sum - 2; ++i) {
        const int bit = ranked[static_cast<std::size_t>(i)].bit;
        remove(p, static_cast<std::uint32_t>(static_cast<std::ptrdiff_t>(p) +
                                             offsets[static_cast<std::size_t>(bit)]));
    }
    ++stats_.branchPoints;
}

void BranchPruning::collectBranchPoints() noexcept {
    // One raster scan finds the branch points and, for bounded searches, labels the regions.
    const std::uint8_t* image = image_.data();
    const std::ptrdiff_t stride = image_.stride();
    const std::uint32_t stamp = params_.boundedSearch ? nextStamp() : 0;
    branchCount_ = 0;
    regionCount_ = 0;
    const int width = image_.width();
    for (int y = 0; y < image_.height(); ++y) {
        const std::uint32_t rowIndex = image_.index(0, y);
        const std::uint8_t* row = image + rowIndex;
        int x = 0;
        while (x < width) {
            if (x + 8 <= width) {  // skeletons are sparse: skip background eight bytes at a time
                std::uint64_t chunk;
                std::memcpy(&chunk, row + x, sizeof chunk);
                if (chunk == 0) {
                    x += 8;
                    continue;
                }
            }
            for (const int end = std::min(x + 8, width); x < end; ++x) {
                if (row[x] == 0) continue;
                const std::uint32_t index = rowIndex + static_cast<std::uint32_t>(x);
                if (kNeighbourCountTable[neighbourCode(row + x, stride)] > 2) {
                    branchPoints_[branchCount_++] = index;
                }
                if (params_.boundedSearch && stamps_[index] != stamp) labelRegion(index, stamp);
            }
        }
    }
    if (params_.scanOrder == PruningScanOrder::kRowMajor) {
        std::copy_n(branchPoints_.begin(), branchCount_, ordered_.begin());
        return;
    }
    // Counting sort by column; raster order already has rows ascending within a column.
    const auto columns = static_cast<std::size_t>(image_.width());
    std::fill_n(columnCounts_.begin(), columns + 1, 0u);
    for (std::uint32_t i = 0; i < branchCount_; ++i) {
        ++columnCounts_[static_cast<std::size_t>(image_.xOf(branchPoints_[i])) + 1];
    }
    for (std::size_t x = 1; x <= columns; ++x) columnCounts_[x] += columnCounts_[x - 1];
    for (std::uint32_t i = 0; i < branchCount_; ++i) {
        const auto x = static_cast<std::size_t>(image_.xOf(branchPoints_[i]));
        ordered_[columnCounts_[x]++] = branchPoints_[i];
    }
}

Status BranchPruning::process(ConstLabelView skeleton, LabelView pruned) noexcept {
    PICKLINE_TRY(checkSize(pruned, skeleton.width(), skeleton.height(), "branch-pruning: output"));
    PICKLINE_TRY(image_.load(skeleton, "branch-pruning: skeleton"));
    stats_ = {};
    firstCount_ = 0;
    collectBranchPoints();
    for (std::uint32_t i = 0; i < branchCount_; ++i) {
        const std::uint32_t p = ordered_[i];
        if ((image_.data()[p] & 1u) != 0) pruneAt(p);
    }
    return image_.store(pruned, "branch-pruning: output");
}

}  // namespace pickline::skeleton
