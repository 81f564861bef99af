#include "algorithms/skeleton/burr_removal.hpp"

#include <algorithm>
#include <cstring>

#include "algorithms/skeleton/neighbourhood.hpp"

namespace pickline::skeleton {

namespace {

constexpr int kMaxLength = 1 << 16;  // longest spur or component length a parameter may name

// The neighbour bit of the only (or lowest) foreground neighbour in `code`.
int lowestBit(unsigned code) noexcept { return __builtin_ctz(code); }

}  // namespace

Status BurrRemoval::configure(const BurrRemovalParams& params, int maxWidth, int maxHeight,
                              Arena& arena) noexcept {
    if (params.maxSpurLength < 0 || params.maxSpurLength > kMaxLength ||
        params.minComponentLength < 0 || params.minComponentLength > kMaxLength ||
        params.maxRounds < 0) {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument,
                             "burr-removal: maxSpurLength %d and minComponentLength %d must be in "
                             "0..%d, maxRounds %d >= 0",
                             params.maxSpurLength, params.minComponentLength, kMaxLength,
                             params.maxRounds);
    }
    PICKLINE_TRY(image_.configure(maxWidth, maxHeight, arena, "burr-removal.image"));
    const std::size_t pixels =
        static_cast<std::size_t>(maxWidth) * static_cast<std::size_t>(maxHeight);
    auto candidates = arena.allocate<Candidate>(pixels, "burr-removal.candidates");
    if (!candidates) return std::unexpected(candidates.error());
    auto sorted = arena.allocate<std::uint32_t>(pixels, "burr-removal.sorted");
    if (!sorted) return std::unexpected(sorted.error());
    params_ = params;
    traceLimit_ = static_cast<std::uint32_t>(std::max(params.maxSpurLength, params.minComponentLength));
    auto counts = arena.allocate<std::uint32_t>(traceLimit_ + 1, "burr-removal.length-counts");
    if (!counts) return std::unexpected(counts.error());
    candidates_ = *candidates;
    sorted_ = *sorted;
    lengthCounts_ = *counts;
    return {};
}

bool BurrRemoval::isFork(std::uint32_t junction, std::uint32_t last) noexcept {
    const std::uint8_t* image = image_.data();
    const std::ptrdiff_t stride = image_.stride();
    const auto offsets = neighbourOffsets(stride);
    auto sumAt = [&](std::uint32_t i) { return kNeighbourCountTable[neighbourCode(image + i, stride)]; };
    auto contains = [](const std::uint32_t* items, int n, std::uint32_t v) {
        for (int i = 0; i < n; ++i) {
            if (items[i] == v) return true;
        }
        return false;
    };
    // The cluster: branch points 8-connected to the junction.
    int clusterSize = 0;
    cluster_[clusterSize++] = junction;
    int exitCount = 0;
    for (int c = 0; c < clusterSize; ++c) {
        for (const std::ptrdiff_t offset : offsets) {
            const auto n = static_cast<std::uint32_t>(static_cast<std::ptrdiff_t>(cluster_[c]) + offset);
            if ((image[n] & 1u) == 0 || n == last) continue;
            if (sumAt(n) >= 3) {
                if (contains(cluster_, clusterSize, n)) continue;
                if (clusterSize == kMaxClusterPixels) return false;  // a tangle: leave it to pruning
                cluster_[clusterSize++] = n;
            } else if (!contains(exits_, exitCount, n)) {
                if (exitCount == kMaxExitPixels) return false;
                exits_[exitCount++] = n;
            }
        }
    }
    // Lines leaving the cluster: exit pixels grouped by 8-adjacency among themselves.
    int groups = 0;
    for (int i = 0; i < exitCount; ++i) exitGroup_[i] = 0;
    for (int i = 0; i < exitCount; ++i) {
        if (exitGroup_[i] != 0) continue;
        exitGroup_[i] = static_cast<std::uint8_t>(++groups);
        for (bool grew = true; grew;) {
            grew = false;
            for (int j = 0; j < exitCount; ++j) {
                if (exitGroup_[j] != 0) continue;
                for (int k = 0; k < exitCount; ++k) {
                    if (exitGroup_[k] != groups) continue;
                    const int dx = image_.xOf(exits_[j]) - image_.xOf(exits_[k]);
                    const int dy = image_.yOf(exits_[j]) - image_.yOf(exits_[k]);
                    if (dx >= -1 && dx <= 1 && dy >= -1 && dy <= 1) {
                        exitGroup_[j] = static_cast<std::uint8_t>(groups);
                        grew = true;
                        break;
                    }
                }
            }
        }
    }
    return groups >= 2;
}

BurrRemoval::Chain BurrRemoval::trace(std::uint32_t start) noexcept {
    const std::uint8_t* image = image_.data();
    const std::ptrdiff_t stride = image_.stride();
    const auto offsets = neighbourOffsets(stride);
    const unsigned startCode = neighbourCode(image + start, stride);
    const int startSum = kNeighbourCountTable[startCode];
    if (startSum == 0) return {ChainEnd::kComponent, 1};
    if (startSum != 1) return {ChainEnd::kLong, 0};

    std::uint32_t length = 1;  // start .. prev
    auto prev = static_cast<std::ptrdiff_t>(start);
    std::ptrdiff_t cur = prev + offsets[static_cast<std::size_t>(lowestBit(startCode))];
    while (true) {
        const unsigned code = neighbourCode(image + cur, stride);
        const int sum = kNeighbourCountTable[code];
        if (sum == 1) return {ChainEnd::kComponent, length + 1};
        if (sum >= 3) {
            const auto junction = static_cast<std::uint32_t>(cur);
            const auto last = static_cast<std::uint32_t>(prev);
            if (!isFork(junction, last)) return {ChainEnd::kTriangle, length, junction, last};
            // The branch point belongs to the spur when, without the chain, it joins nothing.
            unsigned others = code;
            for (int k = 0; k < kNeighbourCount; ++k) {
                if (cur + offsets[static_cast<std::size_t>(k)] == prev) others &= ~(1u << k);
            }
            const std::uint32_t withJunction = kRingGroupsTable[others] <= 1 ? 1u : 0u;
            return {ChainEnd::kFork, length + withJunction, junction, last};
        }
        ++length;
        if (length >= traceLimit_) return {ChainEnd::kLong, length};
        std::ptrdiff_t next = cur;
        for (int k = 0; k < kNeighbourCount; ++k) {
            const std::ptrdiff_t candidate = cur + offsets[static_cast<std::size_t>(k)];
            if (((code >> k) & 1u) != 0 && candidate != prev) {
                next = candidate;
                break;
            }
        }
        prev = cur;
        cur = next;
    }
}

bool BurrRemoval::removable(const Chain& chain) const noexcept {
    if (chain.end == ChainEnd::kFork) {
        return chain.length < static_cast<std::uint32_t>(params_.maxSpurLength);
    }
    if (chain.end == ChainEnd::kComponent) {
        return chain.length < static_cast<std::uint32_t>(params_.minComponentLength);
    }
    return false;
}

void BurrRemoval::erase(std::uint32_t start, std::uint32_t length) noexcept {
    std::uint8_t* image = image_.data();
    const std::ptrdiff_t stride = image_.stride();
    const auto offsets = neighbourOffsets(stride);
    auto p = static_cast<std::ptrdiff_t>(start);
    for (std::uint32_t i = 0; i < length; ++i) {
        // With the previous pixel gone, a chain pixel has one neighbour left: the next one.
        const unsigned code = neighbourCode(image + p, stride);
        image[p] = 0;
        if (code == 0) break;
        p += offsets[static_cast<std::size_t>(lowestBit(code))];
    }
    stats_.pixelsRemoved += length;
}

std::uint32_t BurrRemoval::collect() noexcept {
    const std::uint8_t* image = image_.data();
    const std::ptrdiff_t stride = image_.stride();
    std::uint32_t count = 0;
    std::fill(lengthCounts_.begin(), lengthCounts_.end(), 0u);
    const int width = image_.width();
    for (int y = 0; y < image_.height(); ++y) {
        const std::uint32_t rowIndex = image_.index(0, y);
        for (int x = 0; x < width; ++x) {
            const std::uint32_t index = rowIndex + static_cast<std::uint32_t>(x);
            if (x + 8 <= width) {  // skeletons are sparse: skip background eight bytes at a time
                std::uint64_t chunk;
                std::memcpy(&chunk, image + index, sizeof chunk);
                if (chunk == 0) {
                    x += 7;
                    continue;
                }
            }
            if (image[index] == 0 || kNeighbourCountTable[neighbourCode(image + index, stride)] > 1) {
                continue;
            }
            const Chain chain = trace(index);
            if (!removable(chain)) continue;
            candidates_[count++] = {index, chain.length};
            ++lengthCounts_[chain.length];
        }
    }
    // Counting sort by length, scan order kept among equals.
    std::uint32_t running = 0;
    for (auto& c : lengthCounts_) {
        const std::uint32_t n = c;
        c = running;
        running += n;
    }
    for (std::uint32_t i = 0; i < count; ++i) {
        sorted_[lengthCounts_[candidates_[i].length]++] = candidates_[i].index;
    }
    return count;
}

bool BurrRemoval::runRound() noexcept {
    const std::uint32_t count = collect();
    const std::uint8_t* image = image_.data();
    bool removed = false;  // reads image after each erase
    for (std::uint32_t i = 0; i < count; ++i) {
        const std::uint32_t index = sorted_[i];
        if (image[index] == 0) continue;  // the other end of a component already removed
        const Chain chain = trace(index);  // earlier removals may have changed it
        if (!removable(chain)) continue;
        erase(index, chain.length);
        if (chain.end == ChainEnd::kFork) {
            ++stats_.spursRemoved;
        } else {
            ++stats_.componentsRemoved;
        }
        removed = true;
    }
    return removed;
}

Status BurrRemoval::process(ConstLabelView skeleton, LabelView out) noexcept {
    PICKLINE_TRY(checkSize(out, skeleton.width(), skeleton.height(), "burr-removal: output"));
    PICKLINE_TRY(image_.load(skeleton, "burr-removal: skeleton"));
    stats_ = {};
    while (stats_.rounds < params_.maxRounds) {
        ++stats_.rounds;
        if (!runRound()) {
            stats_.stable = true;
            break;
        }
    }
    return image_.store(out, "burr-removal: output");
}

}  // namespace pickline::skeleton
