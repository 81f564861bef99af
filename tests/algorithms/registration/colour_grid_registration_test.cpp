#include "algorithms/registration/colour_grid_registration.hpp"

#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "algorithms/core/labels.hpp"
#include "algorithms/core/random.hpp"
#include "algorithms/registration/depth_registration.hpp"
#include "tests/algorithms/registration/twin_cameras.hpp"
#include "tests/support/alloc_guard.hpp"

namespace pickline::registration {
namespace {

// Depth 64x48; colour twice as fine with the same field of view and no baseline, so depth pixel
// (u, v) lands on colour pixel (2u + 1, 2v + 1) (centres at integers: 2u + 0.5 rounds up).
using namespace twin;  // NOLINT(google-build-using-namespace): the tests' camera pair

struct ColourGridFixture {
    Arena arena = std::move(*Arena::create(8u << 20));
    DepthRegistration depthReg;
    ColourGridRegistration grid;
    std::vector<std::uint16_t> depth = std::vector<std::uint16_t>(kDw * kDh, 800);
    std::vector<std::uint8_t> labels = std::vector<std::uint8_t>(kCw * kCh, kLabelBackground);

    Status configure(int scale) {
        PICKLINE_TRY(depthReg.configure({}, depthCamera(), colourCamera(), RigidTransform::identity(), arena));
        ColourGridParams p;
        p.scale = scale;
        return grid.configure(p, depthCamera(), colourCamera(), RigidTransform::identity(), arena);
    }
    Expected<ColourGridStats> run() {
        auto l = ConstLabelView::packed(labels.data(), kCw, kCh);
        auto r = depthReg.process(ConstDepthView::packed(depth.data(), kDw, kDh), l);
        if (!r) return std::unexpected(r.error());
        return grid.process(l, depthReg.xyz());
    }
    std::uint32_t index(int u, int v) const { return static_cast<std::uint32_t>(v * kDw + u); }
};

TEST(ColourGridRegistration, ReducesLabelsWithTwigFirstThenFruit) {
    ColourGridFixture f;
    ASSERT_TRUE(f.configure(2));
    EXPECT_EQ(f.grid.width(), 64);
    EXPECT_EQ(f.grid.height(), 48);
    f.labels[static_cast<std::size_t>(10 * kCw + 20)] = kLabelFruit;  // cell (10, 5)
    f.labels[static_cast<std::size_t>(11 * kCw + 21)] = kLabelTwig;   // same cell
    f.labels[static_cast<std::size_t>(20 * kCw + 40)] = kLabelFruit;  // cell (20, 10)
    f.labels[static_cast<std::size_t>(30 * kCw + 60)] = kLabelLeaf;   // cell (30, 15)
    ASSERT_TRUE(f.run());
    EXPECT_EQ(f.grid.labels().at(10, 5), kLabelTwig);
    EXPECT_EQ(f.grid.labels().at(20, 10), kLabelFruit);
    EXPECT_EQ(f.grid.labels().at(30, 15), kLabelBackground);
    EXPECT_EQ(f.grid.labels().at(11, 5), kLabelBackground);
}

// Without a label map (the far survey): the same cells and samples as process(), labels all
// background, and each cell's sample z readable; the depth registration takes no label map then.
TEST(ColourGridRegistration, DepthOnlyGivesTheSameCellsWithoutLabels) {
    ColourGridFixture f;
    ASSERT_TRUE(f.configure(1));
    f.depth[f.index(10, 12)] = 650;
    f.depth[f.index(11, 12)] = 0;
    f.labels[static_cast<std::size_t>(25 * kCw + 21)] = kLabelFruit;
    ASSERT_TRUE(f.run());
    std::vector<std::uint32_t> withLabels(static_cast<std::size_t>(kCw * kCh));
    for (std::uint32_t c = 0; c < withLabels.size(); ++c) withLabels[c] = f.grid.sampleInCell(c);
    EXPECT_EQ(f.grid.labels().at(21, 25), kLabelFruit);

    Arena arena = std::move(*Arena::create(8u << 20));
    DepthRegistration depthOnly;
    RegistrationParams rp;
    rp.gatherLabels = false;
    ASSERT_TRUE(depthOnly.configure(rp, depthCamera(), colourCamera(), RigidTransform::identity(), arena));
    ASSERT_TRUE(depthOnly.process(ConstDepthView::packed(f.depth.data(), kDw, kDh), ConstLabelView{}));
    auto stats = f.grid.processDepth(depthOnly.xyz(), depthOnly.colourPixels(), depthOnly.colourZ());
    ASSERT_TRUE(stats.has_value());
    EXPECT_EQ(stats->samples, static_cast<std::uint32_t>(kDw * kDh - 1));
    for (std::uint32_t c = 0; c < withLabels.size(); ++c) ASSERT_EQ(f.grid.sampleInCell(c), withLabels[c]) << c;
    EXPECT_EQ(f.grid.labels().at(21, 25), kLabelBackground);
    const std::uint32_t cell = static_cast<std::uint32_t>(25 * kCw + 21);  // depth pixel (10, 12)
    EXPECT_EQ(f.grid.sampleInCell(cell), f.index(10, 12));
    EXPECT_FLOAT_EQ(f.grid.sampleZInCell(cell), 650.0f);
    EXPECT_EQ(f.grid.sampleInCell(static_cast<std::uint32_t>(25 * kCw + 23)), ColourGridRegistration::kNoSample);
}

TEST(ColourGridRegistration, EachDepthSampleLandsInItsCell) {
    ColourGridFixture f;
    ASSERT_TRUE(f.configure(2));
    f.depth[f.index(7, 9)] = 0;     // no depth
    f.depth[f.index(8, 9)] = 3000;  // out of range
    auto s = f.run();
    ASSERT_TRUE(s) << s.error().message();
    EXPECT_EQ(s->samples, static_cast<std::uint32_t>(kDw * kDh - 2));
    EXPECT_EQ(s->occupiedCells, s->samples);
    EXPECT_EQ(f.grid.lookup(20, 30, 0, -1), f.index(20, 30));
    EXPECT_EQ(f.grid.lookup(7, 9, 0, -1), ColourGridRegistration::kNoSample);
    // Radius 1: the nearest of the four straight neighbours, in row-then-column order: (7, 8).
    EXPECT_EQ(f.grid.lookup(7, 9, 1, -1), f.index(7, 8));
}

TEST(ColourGridRegistration, ZBufferKeepsTheNearestSampleOfACell) {
    ColourGridFixture f;
    ASSERT_TRUE(f.configure(4));  // cell (a, b) holds depth pixels (2a..2a+1, 2b..2b+1)
    f.depth[f.index(6, 4)] = 900;
    f.depth[f.index(7, 4)] = 700;
    f.depth[f.index(6, 5)] = 750;
    f.depth[f.index(7, 5)] = 700;  // ties keep the first in scan order
    ASSERT_TRUE(f.run());
    EXPECT_EQ(f.grid.lookup(3, 2, 0, -1), f.index(7, 4));
}

TEST(ColourGridRegistration, LookupCanRequireTheCellsLabel) {
    ColourGridFixture f;
    ASSERT_TRUE(f.configure(2));
    for (int y = 0; y < kCh; ++y) f.labels[static_cast<std::size_t>(y * kCw + 51)] = kLabelTwig;  // column 25
    ASSERT_TRUE(f.run());
    EXPECT_EQ(f.grid.lookup(22, 10, 3, kLabelTwig), f.index(25, 10));
    EXPECT_EQ(f.grid.lookup(21, 10, 3, kLabelTwig), ColourGridRegistration::kNoSample);
    EXPECT_EQ(f.grid.lookup(21, 10, 3, -1), f.index(21, 10));
    EXPECT_EQ(f.grid.lookup(21, 10, 99, kLabelTwig), f.index(25, 10)) << "radius clamps to 6";
}

// Every cell and radius, inside the grid and at its edges, with and without a label: the nearest
// occupied cell by (r2, dy, dx), found by trying every cell of the window.
TEST(ColourGridRegistration, LookupEqualsTheNearestCellEverywhere) {
    ColourGridFixture f;
    ASSERT_TRUE(f.configure(2));
    Random random(5);
    for (auto& d : f.depth) d = random.below(3) == 0 ? std::uint16_t{800} : std::uint16_t{0};  // sparse
    for (auto& l : f.labels) l = random.below(4) == 0 ? kLabelTwig : kLabelBackground;
    ASSERT_TRUE(f.run());
    const int w = f.grid.width(), h = f.grid.height();
    for (int label : {-1, static_cast<int>(kLabelTwig)}) {
        for (int r = 0; r <= 6; ++r) {
            for (int y = 0; y < h; ++y) {
                for (int x = 0; x < w; ++x) {
                    std::uint32_t want = ColourGridRegistration::kNoSample;
                    int best = r * r + 1;
                    for (int dy = -r; dy <= r; ++dy) {
                        for (int dx = -r; dx <= r; ++dx) {
                            const int cx = x + dx, cy = y + dy, r2 = dx * dx + dy * dy;
                            if (r2 >= best || cx < 0 || cy < 0 || cx >= w || cy >= h) continue;
                            const auto cell = static_cast<std::uint32_t>(cy * w + cx);
                            if (f.grid.sampleInCell(cell) == ColourGridRegistration::kNoSample) continue;
                            if (label >= 0 && f.grid.labels().at(cx, cy) != label) continue;
                            best = r2;
                            want = f.grid.sampleInCell(cell);
                        }
                    }
                    ASSERT_EQ(f.grid.lookup(x, y, r, label), want) << x << "," << y << " r " << r;
                }
            }
        }
    }
}

TEST(ColourGridRegistration, BaselineShiftsSamplesByTheirDisparity) {
    // 52 mm baseline, colour fx 120: at 800 mm a sample moves 7.8 colour pixels left-to-right.
    ColourGridFixture f;
    RigidTransform t;
    t.translation_mm = {52.0, 0.0, 0.0};
    ASSERT_TRUE(f.depthReg.configure({}, depthCamera(), colourCamera(), t, f.arena));
    ColourGridParams p;
    ASSERT_TRUE(f.grid.configure(p, depthCamera(), colourCamera(), t, f.arena));
    ASSERT_TRUE(f.run());
    // Depth pixel u: colour 2u + 0.5 + 7.8 -> pixel 2u + 8 -> cell u + 4.
    EXPECT_EQ(f.grid.lookup(24, 20, 0, -1), f.index(20, 20));
}

TEST(ColourGridRegistration, WrongSizesAreErrorsAndProcessAllocatesNothing) {
    ColourGridFixture f;
    ASSERT_TRUE(f.configure(2));
    ASSERT_TRUE(f.run());
    std::vector<std::uint8_t> small(64 * 48);
    EXPECT_FALSE(f.grid.process(ConstLabelView::packed(small.data(), 64, 48), f.depthReg.xyz()));
    ColourGridParams bad;
    bad.scale = 0;
    ColourGridRegistration other;
    EXPECT_FALSE(other.configure(bad, depthCamera(), colourCamera(), RigidTransform::identity(), f.arena));
    test::AllocationGuard guard;
    for (int i = 0; i < 5; ++i) ASSERT_TRUE(f.run());
    EXPECT_EQ(guard.total(), 0u);
}

TEST(ColourGridRegistration, SizingPassMatchesTheRealArena) {
    Arena sizer = Arena::sizing();
    ColourGridRegistration a;
    ASSERT_TRUE(a.configure({}, depthCamera(), colourCamera(), RigidTransform::identity(), sizer));
    auto real = Arena::create(sizer.used());
    ASSERT_TRUE(real);
    ColourGridRegistration b;
    ASSERT_TRUE(b.configure({}, depthCamera(), colourCamera(), RigidTransform::identity(), *real));
    EXPECT_EQ(real->used(), sizer.used());
}

// The scale-2 kernel gives the plain loop's labels on random maps of every class, with odd sizes
// (a last cell of one column or one row).
TEST(ColourGridRegistration, FastScale2ReductionEqualsThePlainLoop) {
    Random random(5);
    for (auto [w, h] : {std::pair{128, 96}, std::pair{127, 95}, std::pair{33, 7}}) {
        CameraModel colour;
        colour.intrinsics = {w, h, 120.0, 120.0, (w - 1) / 2.0, (h - 1) / 2.0, {0, 0, 0, 0, 0}};
        std::vector<std::uint8_t> labels(static_cast<std::size_t>(w * h));
        for (auto& l : labels) l = static_cast<std::uint8_t>(random.below(6));
        std::vector<std::uint8_t> grids[2];
        for (int fast = 0; fast < 2; ++fast) {
            Arena arena = std::move(*Arena::create(8u << 20));
            DepthRegistration depthReg;
            ASSERT_TRUE(depthReg.configure({}, depthCamera(), colour, RigidTransform::identity(), arena));
            ColourGridRegistration grid;
            ColourGridParams p;
            p.scale = 2;
            p.fastReduction = fast == 1;
            ASSERT_TRUE(grid.configure(p, depthCamera(), colour, RigidTransform::identity(), arena));
            std::vector<std::uint16_t> depth(kDw * kDh, 800);
            const auto l = ConstLabelView::packed(labels.data(), w, h);
            ASSERT_TRUE(depthReg.process(ConstDepthView::packed(depth.data(), kDw, kDh), l));
            ASSERT_TRUE(grid.process(l, depthReg.xyz()));
            for (int y = 0; y < grid.height(); ++y) {
                for (int x = 0; x < grid.width(); ++x) grids[fast].push_back(grid.labels().at(x, y));
            }
        }
        EXPECT_EQ(grids[0], grids[1]) << w << "x" << h;
        EXPECT_EQ(grids[0].size(), static_cast<std::size_t>(((w + 1) / 2) * ((h + 1) / 2)));
    }
}

// The projected splat clears the last frame's samples row by row as it goes: after a dense frame,
// a sparse one (whole rows and the bottom without depth) leaves exactly the cells that a fresh
// grid fills from it (its cells start at 0, a sample index, not kNoSample), on the plain pair and on one
// whose rotation tilts the rows.
TEST(ColourGridRegistration, ProjectedSplatForgetsTheLastFrame) {
    for (const double roll_deg : {0.0, 8.0}) {
        RigidTransform colourFromDepth = RigidTransform::identity();
        const double a = roll_deg * 3.14159265358979 / 180.0;
        colourFromDepth.rotation << std::cos(a), -std::sin(a), 0.0, std::sin(a), std::cos(a), 0.0, 0.0, 0.0, 1.0;
        std::vector<std::uint32_t> cells[2];
        std::uint32_t occupied[2] = {0, 0};
        for (int fresh = 0; fresh < 2; ++fresh) {
            Random random(17);  // the same sparse frame both times
            Arena arena = std::move(*Arena::create(8u << 20));
            DepthRegistration depthReg;
            ColourGridRegistration grid;
            ASSERT_TRUE(depthReg.configure({}, depthCamera(), colourCamera(), colourFromDepth, arena));
            ASSERT_TRUE(grid.configure({}, depthCamera(), colourCamera(), colourFromDepth, arena));
            std::vector<std::uint8_t> labels(kCw * kCh, kLabelTwig);
            const auto l = ConstLabelView::packed(labels.data(), kCw, kCh);
            std::vector<std::uint16_t> depth(kDw * kDh, 700);
            if (fresh == 0) {  // the dense frame first
                ASSERT_TRUE(depthReg.process(ConstDepthView::packed(depth.data(), kDw, kDh), l));
                ASSERT_TRUE(grid.process(l, depthReg.xyz(), depthReg.colourPixels(), depthReg.colourZ()));
            }
            for (int v = 0; v < kDh; ++v) {
                for (int u = 0; u < kDw; ++u) {
                    const bool hole = v % 7 == 3 || v >= kDh - 6 || random.below(3) == 0;
                    depth[static_cast<std::size_t>(v * kDw + u)] = hole ? std::uint16_t{0} : std::uint16_t{900};
                }
            }
            ASSERT_TRUE(depthReg.process(ConstDepthView::packed(depth.data(), kDw, kDh), l));
            auto s = grid.process(l, depthReg.xyz(), depthReg.colourPixels(), depthReg.colourZ());
            ASSERT_TRUE(s);
            occupied[fresh] = s->occupiedCells;
            for (std::uint32_t c = 0; c < static_cast<std::uint32_t>(grid.width() * grid.height()); ++c) {
                cells[fresh].push_back(grid.sampleInCell(c));
            }
        }
        EXPECT_EQ(cells[0], cells[1]) << "roll " << roll_deg;
        EXPECT_EQ(occupied[0], occupied[1]);
        EXPECT_GT(occupied[1], 0u);
    }
}

// The splat from DepthRegistration's own projections lands every sample in the cell the
// self-projecting splat gives (no baseline here, so both compute the same floats).
TEST(ColourGridRegistration, SplatFromRegistrationProjectionsEqualsItsOwn) {
    Random random(11);
    ColourGridFixture f;
    ASSERT_TRUE(f.configure(2));
    for (auto& d : f.depth) d = static_cast<std::uint16_t>(random.below(8) == 0 ? 0 : 500 + random.below(800));
    for (auto& l : f.labels) l = static_cast<std::uint8_t>(random.below(3));
    auto l = ConstLabelView::packed(f.labels.data(), kCw, kCh);
    ASSERT_TRUE(f.depthReg.process(ConstDepthView::packed(f.depth.data(), kDw, kDh), l));
    auto own = f.grid.process(l, f.depthReg.xyz());
    ASSERT_TRUE(own);
    std::vector<std::uint32_t> cells;
    for (std::uint32_t c = 0; c < static_cast<std::uint32_t>(f.grid.width() * f.grid.height()); ++c) {
        cells.push_back(f.grid.sampleInCell(c));
    }
    auto projected = f.grid.process(l, f.depthReg.xyz(), f.depthReg.colourPixels(), f.depthReg.colourZ());
    ASSERT_TRUE(projected);
    EXPECT_EQ(projected->samples, own->samples);
    EXPECT_EQ(projected->outside, own->outside);
    EXPECT_EQ(projected->occupiedCells, own->occupiedCells);
    EXPECT_GT(own->occupiedCells, 100u);
    for (std::uint32_t c = 0; c < cells.size(); ++c) ASSERT_EQ(f.grid.sampleInCell(c), cells[c]) << "cell " << c;
}

}  // namespace
}  // namespace pickline::registration
