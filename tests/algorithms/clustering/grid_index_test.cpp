#include "algorithms/clustering/grid_index.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "tests/algorithms/clustering/brute_force.hpp"
#include "tests/algorithms/clustering/skeleton_cloud.hpp"
#include "tests/support/alloc_guard.hpp"

namespace pickline::clustering {
namespace {

struct GridFixture {
    Arena arena = std::move(*Arena::create(32u << 20));
    PointCloud cloud;
    GridIndex grid;
    explicit GridFixture(std::size_t capacity) {
        cloud = *PointCloud::create(arena, capacity, "cloud");
        EXPECT_TRUE(grid.configure(capacity, arena));
    }
};

std::vector<std::uint32_t> gridWithin(const GridIndex& g, float qx, float qy, float qz, float r2) {
    std::vector<std::uint32_t> out;
    g.forEachWithin(qx, qy, qz, r2, [&](std::uint32_t j, float) { out.push_back(j); });
    std::sort(out.begin(), out.end());
    return out;
}

TEST(GridIndex, RadiusQueriesEqualBruteForceIncludingLatticeTies) {
    GridFixture f(3000);
    struct Case { double grid; float cell; float radius; std::uint64_t seed; };
    // Lattice clouds put points exactly on cell boundaries and exactly at the radius.
    for (const Case c : {Case{0.0, 10.0f, 10.0f, 1}, Case{0.0, 25.0f, 7.5f, 2},
                         Case{2.5, 10.0f, 10.0f, 3}, Case{5.0, 5.0f, 5.0f, 4}}) {
        test::makeBoxCloud(2000, 200.0, c.grid, c.seed, f.cloud);
        ASSERT_TRUE(f.grid.build(f.cloud, c.cell));
        const float r2 = c.radius * c.radius;
        for (std::size_t i = 0; i < f.cloud.size(); i += 7) {
            const float qx = f.cloud.x()[i], qy = f.cloud.y()[i], qz = f.cloud.z()[i];
            EXPECT_EQ(gridWithin(f.grid, qx, qy, qz, r2), test::bruteWithin(f.cloud, qx, qy, qz, r2))
                << "point " << i << " cell " << c.cell;
        }
    }
}

TEST(GridIndex, KnnDistancesAreBitIdenticalToBruteForce) {
    GridFixture f(3000);
    for (std::uint64_t seed : {11u, 12u}) {
        for (double lattice : {0.0, 3.0}) {
            test::makeBoxCloud(1200, 150.0, lattice, seed, f.cloud);
            const auto rows = test::bruteSortedDistances(f.cloud);
            for (float cell : {4.0f, 15.0f, 60.0f}) {
                ASSERT_TRUE(f.grid.build(f.cloud, cell));
                const std::size_t k = 40;
                std::vector<float> d2(k);
                std::vector<std::uint32_t> idx(k);
                for (std::size_t i = 0; i < f.cloud.size(); ++i) {
                    ASSERT_EQ(f.grid.nearest(static_cast<std::uint32_t>(i), k, d2.data(), idx.data()), k);
                    for (std::size_t j = 0; j < k; ++j) {
                        ASSERT_EQ(d2[j], rows[i][j]) << "point " << i << " rank " << j << " cell " << cell;
                        ASSERT_NE(idx[j], i);
                        ASSERT_EQ(test::bruteD2(f.cloud, i, idx[j]), d2[j]);
                    }
                }
            }
        }
    }
}

TEST(GridIndex, KnnOnSkeletonCloudAndSmallClouds) {
    GridFixture f(2000);
    test::makeSkeletonCloud({.points = 800, .seed = 5}, f.cloud);
    const auto rows = test::bruteSortedDistances(f.cloud);
    ASSERT_TRUE(f.grid.build(f.cloud, 40.0f));
    std::vector<float> d2(100);
    std::vector<std::uint32_t> idx(100);
    for (std::size_t i = 0; i < f.cloud.size(); ++i) {
        ASSERT_EQ(f.grid.nearest(static_cast<std::uint32_t>(i), 100, d2.data(), idx.data()), 100u);
        for (std::size_t j = 0; j < 100; ++j) ASSERT_EQ(d2[j], rows[i][j]);
    }
    // Fewer points than k: every other point, ascending; far-apart points need many shells.
    f.cloud.clear();
    f.cloud.push(0, 0, 900, 0);
    f.cloud.push(0, 0, 900, 1);  // duplicate: distance 0
    f.cloud.push(500, 0, 900, 2);
    f.cloud.push(-3, 4, 900, 3);
    ASSERT_TRUE(f.grid.build(f.cloud, 1.0f));
    ASSERT_EQ(f.grid.nearest(0, 10, d2.data(), idx.data()), 3u);
    EXPECT_EQ(d2[0], 0.0f);
    EXPECT_EQ(idx[0], 1u);
    EXPECT_EQ(d2[1], 25.0f);
    EXPECT_EQ(d2[2], 250000.0f);
}

TEST(GridIndex, RejectsBadInputWithClearErrors) {
    GridFixture f(4);
    f.cloud.push(0, 0, 900, 0);
    EXPECT_FALSE(f.grid.build(f.cloud, 0.0f));
    f.cloud.push(std::numeric_limits<float>::quiet_NaN(), 0, 900, 1);
    auto bad = f.grid.build(f.cloud, 10.0f);
    ASSERT_FALSE(bad);
    EXPECT_NE(std::string(bad.error().message()).find("not finite"), std::string::npos);
    f.cloud.clear();
    f.cloud.push(1e7f, 0, 0, 0);
    EXPECT_FALSE(f.grid.build(f.cloud, 1.0f));  // beyond 21-bit cell coordinates
    std::vector<float> many(5, 0.0f);
    auto over = f.grid.build(many.data(), many.data(), many.data(), 5, 10.0f);
    ASSERT_FALSE(over);
    EXPECT_EQ(over.error().code(), ErrorCode::kCapacity);
}

TEST(GridIndex, SizingPassMatchesRealConfigure) {
    Arena sizing = Arena::sizing();
    GridIndex g;
    ASSERT_TRUE(g.configure(5000, sizing));
    auto arena = Arena::create(sizing.used());
    ASSERT_TRUE(arena);
    GridIndex real;
    EXPECT_TRUE(real.configure(5000, *arena));
    EXPECT_EQ(arena->used(), sizing.used());
}

// blockCells against cellAt for each of the 27 offsets, forwardCells against blockCells, and
// the stored cell halves against fractionInCell, on clouds in the middle of the coordinate range
// (the keyed fast path) and at its edges (the checked path).
void expectBlocksAndSidesConsistent(const GridIndex& g) {
    for (std::uint32_t c = 0; c < g.cellCount(); ++c) {
        std::uint32_t block[27];
        std::uint8_t offsets[27];
        const std::uint32_t n = g.blockCells(c, block, offsets);
        std::vector<std::uint32_t> expected;
        std::vector<std::uint8_t> expectedOffsets;
        for (int dz = -1; dz <= 1; ++dz) {
            for (int dy = -1; dy <= 1; ++dy) {
                for (int dx = -1; dx <= 1; ++dx) {
                    const std::uint32_t d = g.cellAt(g.cellX(c) + dx, g.cellY(c) + dy, g.cellZ(c) + dz);
                    if (d == GridIndex::kNone) continue;
                    expected.push_back(d);
                    expectedOffsets.push_back(static_cast<std::uint8_t>((dx + 1) + 3 * (dy + 1) + 9 * (dz + 1)));
                }
            }
        }
        ASSERT_EQ(std::vector<std::uint32_t>(block, block + n), expected) << "cell " << c;
        ASSERT_EQ(std::vector<std::uint8_t>(offsets, offsets + n), expectedOffsets) << "cell " << c;
        std::uint32_t forward[13];
        std::uint8_t forwardOffsets[13];
        const std::uint32_t m = g.forwardCells(c, forward, forwardOffsets);
        std::vector<std::uint32_t> later;
        for (std::uint32_t k = 0; k < n; ++k) {
            if (offsets[k] > 13) later.push_back(block[k]);
        }
        ASSERT_EQ(std::vector<std::uint32_t>(forward, forward + m), later) << "cell " << c;
        for (std::uint32_t k = 0; k < m; ++k) ASSERT_GT(forwardOffsets[k], 13);
        // With a set of wanted offsets: exactly the forward cells at those offsets.
        const std::uint32_t wanted = 0x5A5A5A5Au ^ (c * 0x9E3779B9u);
        const std::uint32_t mw = g.forwardCells(c, forward, forwardOffsets, wanted);
        std::vector<std::uint32_t> laterWanted;
        for (std::uint32_t k = 0; k < n; ++k) {
            if (offsets[k] > 13 && ((wanted >> offsets[k]) & 1u) != 0) laterWanted.push_back(block[k]);
        }
        ASSERT_EQ(std::vector<std::uint32_t>(forward, forward + mw), laterWanted) << "cell " << c;
    }
    // forEachForwardPair: forwardCells of every cell in order, with the same wanted offsets.
    std::vector<std::uint32_t> pairs, expectedPairs;
    const auto wantedOf = [](std::uint32_t c) { return 0x36C36C36u ^ (c * 0x85EBCA6Bu); };
    g.forEachForwardPair(wantedOf, [&](std::uint32_t c, std::uint32_t d, std::uint8_t offset) {
        pairs.insert(pairs.end(), {c, d, offset});
    });
    for (std::uint32_t c = 0; c < g.cellCount(); ++c) {
        std::uint32_t forward[13];
        std::uint8_t forwardOffsets[13];
        const std::uint32_t m = g.forwardCells(c, forward, forwardOffsets, wantedOf(c));
        for (std::uint32_t k = 0; k < m; ++k) expectedPairs.insert(expectedPairs.end(), {c, forward[k], forwardOffsets[k]});
    }
    ASSERT_EQ(pairs, expectedPairs);
    // The per-slot cell and per-point slot against the runs and sortedIndex; each cell's
    // occupied octants against its points' halves.
    std::vector<unsigned> sides(g.cellCount(), 0u);
    for (std::uint32_t c = 0; c < g.cellCount(); ++c) {
        for (std::uint32_t s = g.cellBegin(c); s < g.cellEnd(c); ++s) {
            ASSERT_EQ(g.sortedCell()[s], c) << "slot " << s;
            ASSERT_EQ(g.pointSlot()[g.sortedIndex()[s]], s) << "slot " << s;
            ASSERT_EQ(g.cellOfPoint(g.sortedIndex()[s]), c) << "slot " << s;
            sides[c] |= 1u << g.sortedSide()[s];
        }
        ASSERT_EQ(g.cellSides()[c], sides[c]) << "cell " << c;
    }
    for (std::uint32_t s = 0; s < g.size(); ++s) {
        const unsigned expected = (g.fractionInCell(g.sortedX()[s]) >= 0.5 ? 1u : 0u) |
                                  (g.fractionInCell(g.sortedY()[s]) >= 0.5 ? 2u : 0u) |
                                  (g.fractionInCell(g.sortedZ()[s]) >= 0.5 ? 4u : 0u);
        ASSERT_EQ(g.sortedSide()[s], expected) << "slot " << s;
    }
}

TEST(GridIndex, BlocksForwardCellsAndSidesAgreeWithTheirDefinitions) {
    GridFixture f(3000);
    for (const double lattice : {0.0, 2.5}) {
        test::makeBoxCloud(2000, 100.0, lattice, 31, f.cloud);
        for (const float cell : {5.0f, 12.0f}) {
            ASSERT_TRUE(f.grid.build(f.cloud, cell));
            expectBlocksAndSidesConsistent(f.grid);
        }
    }
    // Cells at both ends of the 21-bit coordinate range, where neighbours fall out of it.
    f.cloud.clear();
    const double bin = 1.0 * (1.0 + 1.0 / 1024.0);
    const double edge = static_cast<double>(GridIndex::kMaxCellCoordinate) * bin;
    for (int i = 0; i < 40; ++i) {
        // Within the cell (the float spacing there is 1/8 mm), and the cell or one of the two
        // before it along the other axis.
        const double t = 0.1 + 0.7 * static_cast<double>(i) / 40.0;
        const double u = static_cast<double>(i % 3);
        f.cloud.push(static_cast<float>(edge + t * bin), static_cast<float>((u + 0.5) * bin), 900.0f, 0);
        f.cloud.push(static_cast<float>(-edge + t * bin), static_cast<float>(edge - (u - 0.5) * bin), 900.0f, 0);
        f.cloud.push(static_cast<float>(u * bin), 900.0f, static_cast<float>(-edge + t * bin), 0);
    }
    ASSERT_TRUE(f.grid.build(f.cloud, 1.0f));
    EXPECT_GT(f.grid.cellCount(), 6u);
    expectBlocksAndSidesConsistent(f.grid);
}

TEST(GridIndex, BuildAndQueriesDoNotAllocate) {
    GridFixture f(6000);
    test::makeSkeletonCloud({.points = 5000, .seed = 9}, f.cloud);
    std::vector<float> d2(64);
    std::vector<std::uint32_t> idx(64);
    ASSERT_TRUE(f.grid.build(f.cloud, 20.0f));  // warm-up
    test::AllocationGuard guard;
    std::uint64_t total = 0;
    for (int frame = 0; frame < 20; ++frame) {
        ASSERT_TRUE(f.grid.build(f.cloud, 20.0f));
        for (std::uint32_t i = 0; i < f.cloud.size(); i += 50) {
            total += f.grid.countWithin(f.cloud.x()[i], f.cloud.y()[i], f.cloud.z()[i], 400.0f);
            total += f.grid.nearest(i, 64, d2.data(), idx.data());
        }
    }
    EXPECT_EQ(guard.total(), 0u);
    EXPECT_GT(total, 0u);
}

}  // namespace
}  // namespace pickline::clustering
