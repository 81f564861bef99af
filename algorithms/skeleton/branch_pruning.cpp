#include "algorithms/skeleton/branch_pruning.hpp"

#include <algorithm>
#include <array>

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
    auto ordered = arena.allocate<std::uint32_t>(pixels, "branch-pruning.ordered");
    if (!ordered) return std::unexpected(ordered.error());
    auto columns = arena.allocate<std::uint32_t>(static_cast<std::size_t>(maxWidth) + 1,
                                                 "branch-pruning.column-counts");
    if (!columns) return std::unexpected(columns.error());
    params_ = params;
    stamps_ = *stamps;
    stack_ = *stack;
    branchPoints_ = *points;
    ordered_ = *ordered;
    columnCounts_ = *columns;
    stamp_ = 0;
    return {};
}

void BranchPruning::nextStamp() noexcept {
    if (++stamp_ == 0) {  // after 2^32 searches: forget every old stamp
        std::fill(stamps_.begin(), stamps_.end(), 0u);
        stamp_ = 1;
    }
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

BranchPruning::Split BranchPruning::measure(std::uint32_t p, std::uint32_t q) noexcept {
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

void BranchPruning::remove(std::uint32_t p, std::uint32_t q) noexcept {
    std::uint8_t* image = image_.data();
    const std::ptrdiff_t stride = image_.stride();
    const unsigned code = neighbourCode(image + q, stride);
    image[q] = 0;
    ++stats_.pixelsRemoved;
    if (kRingGroupsTable[code] <= 1) return;  // nothing hangs off q alone
    const auto offsets = neighbourOffsets(stride);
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
    const std::uint8_t* image = image_.data();
    const std::ptrdiff_t stride = image_.stride();
    branchCount_ = 0;
    for (int y = 0; y < image_.height(); ++y) {
        const std::uint32_t rowIndex = image_.index(0, y);
        for (int x = 0; x < image_.width(); ++x) {
            const std::uint32_t index = rowIndex + static_cast<std::uint32_t>(x);
            if (image[index] != 0 && kNeighbourCountTable[neighbourCode(image + index, stride)] > 2) {
                branchPoints_[branchCount_++] = index;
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
