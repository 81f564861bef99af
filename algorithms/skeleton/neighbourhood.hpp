// The 8-neighbourhood of a pixel as one byte, and the 256-entry tables the skeleton stages read.
//
// Bit k of a neighbourhood code is set when neighbour k is foreground, in Zhang and Suen's order
// P2..P9 (north, then clockwise):
//
//     P9 P2 P3        bit7 bit0 bit1
//     P8 P1 P4   =    bit6  p   bit2
//     P7 P6 P5        bit5 bit4 bit3
//
// The litchi paper (Sec. II-B-2, Fig. 6-b) numbers the same positions FLAG 1..9 row by row
// (1 2 3 / 4 P 6 / 7 8 9); kFlagOfBit and kBitOfFlag translate.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace pickline::skeleton {

inline constexpr int kNeighbourCount = 8;

// (dx, dy) of neighbour bit k; y grows downwards.
inline constexpr std::array<int, kNeighbourCount> kNeighbourDx = {0, 1, 1, 1, 0, -1, -1, -1};
inline constexpr std::array<int, kNeighbourCount> kNeighbourDy = {-1, -1, 0, 1, 1, 1, 0, -1};

// FLAG position (Fig. 6-b) of neighbour bit k, and the bit of each FLAG position in FLAG order.
inline constexpr std::array<int, kNeighbourCount> kFlagOfBit = {2, 3, 6, 9, 8, 7, 4, 1};
inline constexpr std::array<int, kNeighbourCount> kBitsInFlagOrder = {7, 0, 1, 6, 2, 5, 4, 3};

// Offsets of the eight neighbours, bit order, in an image with rows `stride` bytes apart.
inline constexpr std::array<std::ptrdiff_t, kNeighbourCount> neighbourOffsets(
    std::ptrdiff_t stride) noexcept {
    std::array<std::ptrdiff_t, kNeighbourCount> offsets{};
    for (int k = 0; k < kNeighbourCount; ++k) {
        offsets[static_cast<std::size_t>(k)] =
            kNeighbourDy[static_cast<std::size_t>(k)] * stride +
            kNeighbourDx[static_cast<std::size_t>(k)];
    }
    return offsets;
}

// The code of the pixel at p from bit 0 of its neighbours (the other bits may hold marks).
inline unsigned neighbourCode(const std::uint8_t* p, std::ptrdiff_t stride) noexcept {
    const std::uint8_t* up = p - stride;
    const std::uint8_t* down = p + stride;
    return (up[0] & 1u) | ((up[1] & 1u) << 1) | ((p[1] & 1u) << 2) | ((down[1] & 1u) << 3) |
           ((down[0] & 1u) << 4) | ((down[-1] & 1u) << 5) | ((p[-1] & 1u) << 6) |
           ((up[-1] & 1u) << 7);
}

namespace detail {

inline constexpr int popCount8(unsigned code) noexcept {
    int n = 0;
    for (int k = 0; k < kNeighbourCount; ++k) n += static_cast<int>((code >> k) & 1u);
    return n;
}

// Zhang and Suen (1984): p is deleted in sub-iteration 1 when 2 <= B <= 6, A == 1,
// P2*P4*P6 == 0 and P4*P6*P8 == 0; in sub-iteration 2 the last two become P2*P4*P8 == 0 and
// P2*P6*P8 == 0. B counts foreground neighbours, A the 0->1 transitions around P2..P9,P2.
inline constexpr std::uint8_t zhangSuenEntry(unsigned code) noexcept {
    auto bit = [code](int k) { return (code >> k) & 1u; };
    const int b = popCount8(code);
    int a = 0;
    for (int k = 0; k < kNeighbourCount; ++k) {
        a += static_cast<int>(bit(k) == 0 && bit((k + 1) % kNeighbourCount) == 1);
    }
    const unsigned p2 = bit(0), p4 = bit(2), p6 = bit(4), p8 = bit(6);
    if (b < 2 || b > 6 || a != 1) return 0;
    std::uint8_t entry = 0;
    if ((p2 & p4 & p6) == 0 && (p4 & p6 & p8) == 0) entry |= 1u;
    if ((p2 & p4 & p8) == 0 && (p2 & p6 & p8) == 0) entry |= 2u;
    return entry;
}

// Groups of foreground neighbours that touch each other (Chebyshev distance 1) inside the ring.
inline constexpr std::uint8_t ringGroupsEntry(unsigned code) noexcept {
    unsigned unseen = code;
    int groups = 0;
    while (unseen != 0) {
        ++groups;
        unsigned front = unseen & (~unseen + 1u);  // lowest set bit starts a group
        unseen &= ~front;
        while (front != 0) {
            unsigned next = 0;
            for (int k = 0; k < kNeighbourCount; ++k) {
                if (((front >> k) & 1u) == 0) continue;
                for (int j = 0; j < kNeighbourCount; ++j) {
                    const int dx = kNeighbourDx[static_cast<std::size_t>(k)] -
                                   kNeighbourDx[static_cast<std::size_t>(j)];
                    const int dy = kNeighbourDy[static_cast<std::size_t>(k)] -
                                   kNeighbourDy[static_cast<std::size_t>(j)];
                    if (dx >= -1 && dx <= 1 && dy >= -1 && dy <= 1) next |= 1u << j;
                }
            }
            front = next & unseen;
            unseen &= ~front;
        }
    }
    return static_cast<std::uint8_t>(groups);
}

// Bits of the ring positions that touch neighbour position k (Chebyshev distance 1, k excluded).
inline constexpr std::uint8_t ringAdjacentEntry(unsigned k) noexcept {
    unsigned mask = 0;
    for (unsigned j = 0; j < kNeighbourCount; ++j) {
        const int dx = kNeighbourDx[k] - kNeighbourDx[j];
        const int dy = kNeighbourDy[k] - kNeighbourDy[j];
        if (j != k && dx >= -1 && dx <= 1 && dy >= -1 && dy <= 1) mask |= 1u << j;
    }
    return static_cast<std::uint8_t>(mask);
}

template <typename F>
inline constexpr std::array<std::uint8_t, 256> makeTable(F entry) noexcept {
    std::array<std::uint8_t, 256> table{};
    for (unsigned code = 0; code < 256; ++code) table[code] = entry(code);
    return table;
}

}  // namespace detail

// kRingAdjacent[k]: the ring positions next to position k.
inline constexpr std::array<std::uint8_t, kNeighbourCount> kRingAdjacent = {
    detail::ringAdjacentEntry(0), detail::ringAdjacentEntry(1), detail::ringAdjacentEntry(2),
    detail::ringAdjacentEntry(3), detail::ringAdjacentEntry(4), detail::ringAdjacentEntry(5),
    detail::ringAdjacentEntry(6), detail::ringAdjacentEntry(7)};

namespace detail {

// The ring group (as a bit set) of `code` that contains bit `k`.
inline constexpr std::uint8_t ringGroupEntry(unsigned code, int k) noexcept {
    unsigned group = 1u << k;
    for (bool grew = true; grew;) {
        grew = false;
        for (int j = 0; j < kNeighbourCount; ++j) {
            if (((code >> j) & 1u) == 0 || ((group >> j) & 1u) != 0) continue;
            if ((kRingAdjacent[static_cast<std::size_t>(j)] & group) != 0) {
                group |= 1u << j;
                grew = true;
            }
        }
    }
    return static_cast<std::uint8_t>(group);
}

inline constexpr std::array<std::array<std::uint8_t, kNeighbourCount>, 256> makeRingGroupTable() noexcept {
    std::array<std::array<std::uint8_t, kNeighbourCount>, 256> table{};
    for (unsigned code = 0; code < 256; ++code) {
        for (int k = 0; k < kNeighbourCount; ++k) {
            table[code][static_cast<std::size_t>(k)] = ringGroupEntry(code | (1u << k), k);
        }
    }
    return table;
}

}  // namespace detail

// kRingGroupOf[code][k]: the ring group, as a bit set, that neighbour k belongs to in `code`.
inline constexpr auto kRingGroupOf = detail::makeRingGroupTable();

// Bit 0: deletable in the first sub-iteration, bit 1: in the second.
inline constexpr std::array<std::uint8_t, 256> kZhangSuenTable =
    detail::makeTable(detail::zhangSuenEntry);
// SUM of the paper: the number of foreground neighbours.
inline constexpr std::array<std::uint8_t, 256> kNeighbourCountTable =
    detail::makeTable([](unsigned code) { return static_cast<std::uint8_t>(detail::popCount8(code)); });
// Removing a pixel whose neighbours form one ring group cannot disconnect anything.
inline constexpr std::array<std::uint8_t, 256> kRingGroupsTable =
    detail::makeTable(detail::ringGroupsEntry);

}  // namespace pickline::skeleton
