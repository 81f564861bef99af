#include "algorithms/skeleton/zhang_suen_bitplane.hpp"

#include <array>
#include <bit>
#include <cstring>

#include "algorithms/skeleton/padded_mask.hpp"

namespace pickline::skeleton {

namespace {

constexpr int kWordBits = 64;
constexpr std::uint64_t kByteLowBits = 0x0101010101010101ull;
// (b0..b7 as bytes 0/1) * kGatherBits >> 56 = the byte b7..b0: byte k lands on bit k.
constexpr std::uint64_t kGatherBits = 0x0102040810204080ull;

// Bit k of a byte spread to byte k of a word (0/1 per byte): the inverse of the gather.
constexpr std::array<std::uint64_t, 256> makeSpreadTable() noexcept {
    std::array<std::uint64_t, 256> table{};
    for (unsigned b = 0; b < 256; ++b) {
        std::uint64_t v = 0;
        for (unsigned k = 0; k < 8; ++k) v |= static_cast<std::uint64_t>((b >> k) & 1u) << (8 * k);
        table[b] = v;
    }
    return table;
}
constexpr std::array<std::uint64_t, 256> kSpread = makeSpreadTable();

// Eight mask bytes (any non-zero = foreground) to eight bits, byte k to bit k.
inline std::uint64_t gatherBytes(std::uint64_t bytes) noexcept {
    std::uint64_t v = bytes | (bytes >> 1);
    v |= v >> 2;
    v |= v >> 4;  // bit 8k: OR of the bits of byte k (higher bytes only reach bits above 8k)
    return ((v & kByteLowBits) * kGatherBits) >> 56;
}

// The row shifted so that each bit holds its east (x + 1) or west (x - 1) neighbour.
inline std::uint64_t east(const std::uint64_t* row, std::size_t j) noexcept {
    return (row[j] >> 1) | (row[j + 1] << 63);
}
inline std::uint64_t west(const std::uint64_t* row, std::size_t j) noexcept {
    return (row[j] << 1) | (row[j - 1] >> 63);
}

// The pixels of word j of row c (rows n above, s below) that sub-iteration 1 (secondRule false)
// or 2 deletes; see the header for the formulation.
template <bool kSecondRule>
inline std::uint64_t deletable(const std::uint64_t* n, const std::uint64_t* c,
                               const std::uint64_t* s, std::size_t j) noexcept {
    const std::uint64_t p2 = n[j], p3 = east(n, j), p4 = east(c, j), p5 = east(s, j);
    const std::uint64_t p6 = s[j], p7 = west(s, j), p8 = west(c, j), p9 = west(n, j);
    // A == 1: exactly one of the transitions is set.
    const std::uint64_t t[8] = {~p2 & p3, ~p3 & p4, ~p4 & p5, ~p5 & p6,
                                ~p6 & p7, ~p7 & p8, ~p8 & p9, ~p9 & p2};
    std::uint64_t once = t[0];
    std::uint64_t twice = 0;
    for (int k = 1; k < 8; ++k) {
        twice |= once & t[k];
        once |= t[k];
    }
    const std::uint64_t oneRun = once & ~twice;
    // With one run: B >= 2 and B <= 6.
    const std::uint64_t pairSet = (p2 & p3) | (p3 & p4) | (p4 & p5) | (p5 & p6) | (p6 & p7) |
                                  (p7 & p8) | (p8 & p9) | (p9 & p2);
    const std::uint64_t noPairClear = (p2 | p3) & (p3 | p4) & (p4 | p5) & (p5 | p6) & (p6 | p7) &
                                      (p7 | p8) & (p8 | p9) & (p9 | p2);
    const std::uint64_t rule = kSecondRule ? ~(p2 & p8 & (p4 | p6)) : ~(p4 & p6 & (p2 | p8));
    return c[j] & oneRun & pairSet & ~noPairClear & rule;
}

}  // namespace

Status ZhangSuenBitplane::configure(int maxWidth, int maxHeight, Arena& arena) noexcept {
    PICKLINE_TRY(checkMaxSize(maxWidth, maxHeight, "zhang-suen-bitplane"));
    const std::size_t words = static_cast<std::size_t>((maxWidth + kWordBits - 1) / kWordBits) + 2;
    const std::size_t rows = static_cast<std::size_t>(maxHeight) + 2;
    auto plane = arena.allocate<std::uint64_t>(words * rows, "zhang-suen.bitplane");
    if (!plane) return std::unexpected(plane.error());
    auto changed = arena.allocate<std::uint8_t>(words * rows, "zhang-suen.bitplane_changed");
    if (!changed) return std::unexpected(changed.error());
    auto rowChanged = arena.allocate<std::uint8_t>(rows, "zhang-suen.bitplane_row_changed");
    if (!rowChanged) return std::unexpected(rowChanged.error());
    auto active = arena.allocate<std::uint8_t>(words, "zhang-suen.bitplane_active");
    if (!active) return std::unexpected(active.error());
    auto deletions = arena.allocate<std::uint64_t>(2 * words, "zhang-suen.bitplane_deletions");
    if (!deletions) return std::unexpected(deletions.error());
    plane_ = *plane;
    changed_ = *changed;
    rowChanged_ = *rowChanged;
    active_ = *active;
    deletions_ = *deletions;
    maxWidth_ = maxWidth;
    maxHeight_ = maxHeight;
    return {};
}

void ZhangSuenBitplane::load(ConstLabelView mask) noexcept {
    width_ = mask.width();
    height_ = mask.height();
    words_ = static_cast<std::size_t>((width_ + kWordBits - 1) / kWordBits) + 2;
    const std::size_t rows = static_cast<std::size_t>(height_) + 2;
    std::memset(plane_.data(), 0, words_ * rows * sizeof(std::uint64_t));
    std::memset(changed_.data(), 0, words_ * rows);
    std::memset(rowChanged_.data(), 0, rows);
    const auto width = static_cast<std::size_t>(width_);
    for (int y = 0; y < height_; ++y) {
        const std::uint8_t* in = mask.row(y);
        std::uint64_t* out = plane_.data() + static_cast<std::size_t>(y + 1) * words_ + 1;
        std::size_t x = 0;
        for (; x + 8 <= width; x += 8) {
            std::uint64_t bytes;
            std::memcpy(&bytes, in + x, sizeof bytes);
            if (bytes == 0) continue;
            out[x / kWordBits] |= gatherBytes(bytes) << (x % kWordBits);
        }
        for (; x < width; ++x) {
            if (in[x] != 0) out[x / kWordBits] |= std::uint64_t{1} << (x % kWordBits);
        }
    }
}

void ZhangSuenBitplane::store(LabelView skeleton) const noexcept {
    const auto width = static_cast<std::size_t>(width_);
    for (int y = 0; y < height_; ++y) {
        const std::uint64_t* in = plane_.data() + static_cast<std::size_t>(y + 1) * words_ + 1;
        std::uint8_t* out = skeleton.row(y);
        std::size_t x = 0;
        for (; x + 8 <= width; x += 8) {
            const auto bits = static_cast<unsigned>((in[x / kWordBits] >> (x % kWordBits)) & 0xFFu);
            std::memcpy(out + x, &kSpread[bits], sizeof(std::uint64_t));
        }
        for (; x < width; ++x) {
            out[x] = static_cast<std::uint8_t>((in[x / kWordBits] >> (x % kWordBits)) & 1u);
        }
    }
}

std::uint32_t ZhangSuenBitplane::applyRow(int row, const std::uint64_t* del, bool any,
                                          std::uint8_t bit, std::uint8_t keep) noexcept {
    const auto r = static_cast<std::size_t>(row);
    std::uint64_t* words = plane_.data() + r * words_;
    std::uint8_t* changed = changed_.data() + r * words_;
    std::uint32_t count = 0;
    for (std::size_t j = 1; j + 1 < words_; ++j) {
        words[j] &= ~del[j];
        changed[j] = static_cast<std::uint8_t>((changed[j] & keep) | (del[j] != 0 ? bit : 0u));
        count += static_cast<std::uint32_t>(std::popcount(del[j]));
    }
    rowChanged_[r] = static_cast<std::uint8_t>((rowChanged_[r] & keep) | (any ? bit : 0u));
    return count;
}

std::uint32_t ZhangSuenBitplane::subIteration(int index) noexcept {
    const bool full = index < 2;
    const bool second = (index & 1) != 0;
    const auto bit = static_cast<std::uint8_t>(1u << (index & 1));
    const auto keep = static_cast<std::uint8_t>(~bit);
    const std::size_t w = words_;
    const std::uint64_t* plane = plane_.data();
    const std::uint8_t* changed = changed_.data();
    std::uint8_t* active = active_.data();
    std::uint32_t deleted = 0;
    bool pendingRow = false;  // the previous row was evaluated and waits to be applied
    bool pendingAny = false;
    for (int y = 1; y <= height_; ++y) {
        const auto r = static_cast<std::size_t>(y);
        std::uint64_t* del = deletions_.data() + (r & 1u) * w;
        const bool evaluate =
            full || (rowChanged_[r - 1] | rowChanged_[r] | rowChanged_[r + 1]) != 0;
        bool any = false;
        if (evaluate) {
            const std::uint64_t* n = plane + (r - 1) * w;
            const std::uint64_t* c = plane + r * w;
            const std::uint64_t* s = plane + (r + 1) * w;
            if (!full) {
                // Words whose 3x3 block of words changed in the last two sub-iterations.
                const std::uint8_t* up = changed + (r - 1) * w;
                const std::uint8_t* here = changed + r * w;
                const std::uint8_t* down = changed + (r + 1) * w;
                for (std::size_t j = 0; j < w; ++j) {
                    active[j] = static_cast<std::uint8_t>(up[j] | here[j] | down[j]);
                }
                std::uint8_t left = active[0];
                std::uint8_t centre = active[1];
                for (std::size_t j = 1; j + 1 < w; ++j) {
                    const std::uint8_t right = active[j + 1];
                    active[j] = static_cast<std::uint8_t>(left | centre | right);
                    left = centre;
                    centre = right;
                }
            }
            for (std::size_t j = 1; j + 1 < w; ++j) {
                std::uint64_t d = 0;
                if (c[j] != 0 && (full || active[j] != 0)) {
                    d = second ? deletable<true>(n, c, s, j) : deletable<false>(n, c, s, j);
                }
                del[j] = d;
                any = any || d != 0;
            }
        }
        // The previous row's old pixels have been read by this row: apply its deletions.
        if (pendingRow) {
            deleted += applyRow(y - 1, deletions_.data() + ((r - 1) & 1u) * w, pendingAny, bit, keep);
        }
        pendingRow = evaluate;
        pendingAny = any;
    }
    if (pendingRow) {
        const auto r = static_cast<std::size_t>(height_);
        deleted += applyRow(height_, deletions_.data() + (r & 1u) * w, pendingAny, bit, keep);
    }
    return deleted;
}

ZhangSuenBitplane::Result ZhangSuenBitplane::process(ConstLabelView mask, LabelView skeleton,
                                                     int maxSubIterations) noexcept {
    load(mask);
    Result result;
    std::uint32_t oneBack = 0;
    std::uint32_t twoBack = 0;
    int index = 0;
    while (maxSubIterations == 0 || index < maxSubIterations) {
        if (index >= 2 && oneBack == 0 && twoBack == 0) {
            result.converged = true;
            break;
        }
        const std::uint32_t deleted = subIteration(index);
        result.deleted += deleted;
        twoBack = oneBack;
        oneBack = deleted;
        ++index;
    }
    if (!result.converged && index >= 2 && oneBack == 0 && twoBack == 0) result.converged = true;
    result.subIterations = index;
    store(skeleton);
    return result;
}

}  // namespace pickline::skeleton
