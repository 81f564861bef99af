// The close shot's stages on masks drawn in the tests, and the pipeline on synthetic frames.
#include "algorithms/pipelines/stem_close/stem_close_pipeline.hpp"

#include <cmath>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "algorithms/segmentation/label_instances.hpp"
#include "tests/algorithms/pipelines/stem_close_scene.hpp"
#include "tests/support/alloc_guard.hpp"

namespace pickline::pipelines {
namespace {

using segmentation::InstanceMask;
using test::CloseScene;

// An instance as a model gives it: its own full-frame plane (value 1 inside), centre and area
// computed from it. The test double of an instance-segmentation model's output.
struct OwnMask {
    int w = 0, h = 0;
    std::vector<std::uint16_t> plane;

    static std::unique_ptr<OwnMask> box(int w, int h, int x0, int y0, int x1, int y1) {
        auto m = std::make_unique<OwnMask>();
        m->w = w;
        m->h = h;
        m->plane.assign(static_cast<std::size_t>(w * h), 0);
        m->add(x0, y0, x1, y1);
        return m;
    }
    void add(int x0, int y0, int x1, int y1) {
        for (int y = y0; y <= y1; ++y) {
            for (int x = x0; x <= x1; ++x) plane[static_cast<std::size_t>(y * w + x)] = 1;
        }
    }
    InstanceMask instance() const {
        InstanceMask m;
        m.mask = ImageView<const std::uint16_t>::packed(plane.data(), w, h);
        double sx = 0, sy = 0;
        for (int y = 0; y < h; ++y) {
            for (int x = 0; x < w; ++x) {
                if (plane[static_cast<std::size_t>(y * w + x)] == 0) continue;
                ++m.area;
                sx += x;
                sy += y;
            }
        }
        m.centreX_px = static_cast<float>(sx / m.area);
        m.centreY_px = static_cast<float>(sy / m.area);
        return m;
    }
};

// ---- selection (main_fork.hpp) ----

TEST(StemCloseSelection, CentreLineAndImageCentreRulesChooseTheirBunch) {
    // Image 320x240, centre (159.5, 119.5). A: on the centre line, 60 px below the centre;
    // B: 45 px to the left, level with the centre.
    auto a = OwnMask::box(320, 240, 140, 160, 179, 199);  // centre (159.5, 179.5)
    auto b = OwnMask::box(320, 240, 100, 100, 128, 139);  // centre (114, 119.5)
    const InstanceMask bunches[2] = {a->instance(), b->instance()};
    EXPECT_EQ(centreBunch(bunches, 159.5f, 119.5f, CentreRule::kCentreLine), 0);
    EXPECT_EQ(centreBunch(bunches, 159.5f, 119.5f, CentreRule::kImageCentre), 1);
    EXPECT_EQ(centreBunch(std::span<const InstanceMask>{}, 159.5f, 119.5f, CentreRule::kCentreLine),
              -1);
}

TEST(StemCloseSelection, KeepsForksCentredInsideTheBunchAndTakesTheUppermost) {
    auto bunch = OwnMask::box(320, 240, 100, 50, 220, 200);
    auto low = OwnMask::box(320, 240, 150, 150, 170, 160);    // inside, lower
    auto high = OwnMask::box(320, 240, 150, 80, 170, 90);     // inside, uppermost
    auto outside = OwnMask::box(320, 240, 240, 20, 260, 30);  // higher still, outside the bunch
    auto straddle = OwnMask::box(320, 240, 90, 40, 104, 70);  // overlaps, centre (97, 55) outside
    const InstanceMask b = bunch->instance();
    const InstanceMask forks[4] = {low->instance(), outside->instance(), high->instance(),
                                   straddle->instance()};
    const ForkChoice c = mainFork(b, forks);
    EXPECT_EQ(c.fork, 2);
    EXPECT_EQ(c.inside, 2u);
    const InstanceMask onlyOutside[1] = {outside->instance()};
    const ForkChoice none = mainFork(b, onlyOutside);
    EXPECT_EQ(none.fork, -1);
    EXPECT_EQ(none.inside, 0u);
}

// ---- stem mask (stem_mask.hpp) ----

struct MaskStage {
    Arena arena;
    StemMask stage;
};

std::unique_ptr<MaskStage> maskStage(int w, int h) {
    Arena sizing = Arena::sizing();
    StemMask probe;
    EXPECT_TRUE(probe.configure({}, w, h, sizing).has_value());
    auto s = std::make_unique<MaskStage>(MaskStage{std::move(*Arena::create(sizing.used())), {}});
    EXPECT_TRUE(s->stage.configure({}, w, h, s->arena).has_value());
    return s;
}

TEST(StemCloseStemMask, TakesTheBunchAboveTheForkAndTheLargestPiece) {
    CloseScene scene = CloseScene::make(320, 240, 300.0);
    scene.bunch(160, 10, 100, 5, 10, 40);
    scene.fill(120, 60, 135, 75, kLabelBunch);  // a stray piece beside the stem, above the fork
    segmentation::LabelInstances source;
    Arena arena = std::move(*Arena::create(4u << 20));
    ASSERT_TRUE(source.configure(320, 240, arena).has_value());
    auto inst = source.process(ConstColourView{}, scene.labelView());
    ASSERT_TRUE(inst.has_value());
    ASSERT_EQ(inst->bunches.size(), 2u);  // the stray piece is a bunch of its own too
    auto s = maskStage(320, 240);
    auto stats = s->stage.process(inst->bunches[0], inst->forks[0]);
    ASSERT_TRUE(stats.has_value()) << stats.error().message();
    EXPECT_EQ(stats->cutRow, 90);
    EXPECT_EQ(stats->pieces, 1u);  // the stray piece is no part of this bunch
    EXPECT_EQ(stats->keptPixels, 5u * 80u);
    EXPECT_FALSE(stats->empty);
    // The kept piece's own box: the stem's 5 columns, rows 10-89.
    EXPECT_EQ(s->stage.x0(), 158);
    EXPECT_EQ(s->stage.y0(), 10);
    const ConstLabelView m = s->stage.mask();
    EXPECT_EQ(m.width(), 5);
    EXPECT_EQ(m.height(), 80);
    for (int y = 0; y < m.height(); ++y) {
        for (int x = 0; x < m.width(); ++x) ASSERT_EQ(m.at(x, y), 1) << x << "," << y;
    }

    // The same bunch with a break in its stem (rows 40-45): the longer lower section is kept.
    scene.fill(158, 40, 162, 45, kLabelBackground);
    inst = source.process(ConstColourView{}, scene.labelView());
    ASSERT_TRUE(inst.has_value());
    // The upper section is now a bunch instance of its own; the main one starts below the gap.
    const InstanceMask& main = inst->bunches[inst->bunches[0].area > inst->bunches[1].area ? 0 : 1];
    stats = s->stage.process(main, inst->forks[0]);
    ASSERT_TRUE(stats.has_value());
    EXPECT_EQ(stats->pieces, 1u);
    EXPECT_EQ(stats->keptPixels, 5u * 44u);
    EXPECT_EQ(s->stage.y0(), 46);
}

TEST(StemCloseStemMask, BrokenStemOfOneModelMaskKeepsTheLongestSection) {
    // A model's bunch mask may hold a stem cut in two (the paper's "intermittent" case).
    auto bunch = OwnMask::box(200, 200, 98, 10, 102, 35);  // upper section, 26 rows
    bunch->add(98, 42, 102, 89);                           // lower section, 48 rows
    bunch->add(80, 90, 120, 180);                          // fruits around the fork
    auto fork = OwnMask::box(200, 200, 90, 90, 110, 105);
    auto s = maskStage(200, 200);
    auto stats = s->stage.process(bunch->instance(), fork->instance());
    ASSERT_TRUE(stats.has_value());
    EXPECT_EQ(stats->cutRow, 90);
    EXPECT_EQ(stats->pieces, 2u);
    EXPECT_EQ(stats->keptPixels, 5u * 48u);
    EXPECT_EQ(s->stage.y0(), 42);  // the lower section's box
    EXPECT_EQ(s->stage.x0(), 98);
    EXPECT_EQ(s->stage.mask().height(), 48);
    EXPECT_EQ(s->stage.mask().at(2, 8), 1);

    // The fork at the top of the bunch: nothing above it.
    auto top = OwnMask::box(200, 200, 90, 10, 110, 20);
    stats = s->stage.process(bunch->instance(), top->instance());
    ASSERT_TRUE(stats.has_value());
    EXPECT_TRUE(stats->empty);
    EXPECT_EQ(stats->keptPixels, 0u);
}

TEST(StemCloseStemMask, ANeighboursLongerStemInTheSameInstanceIsNotTaken) {
    // A touching neighbour merged into the bunch's instance: its stem (columns 150-154, rows
    // 5-89, 85 rows) is larger than the bunch's own (columns 98-102, rows 50-89, 40 rows); both
    // reach the row above the fork (90), the bunch's own is the one at the fork's centre column.
    auto bunch = OwnMask::box(200, 200, 98, 50, 102, 89);
    bunch->add(150, 5, 154, 89);
    bunch->add(80, 90, 160, 180);
    auto fork = OwnMask::box(200, 200, 90, 90, 110, 105);
    auto s = maskStage(200, 200);
    auto stats = s->stage.process(bunch->instance(), fork->instance());
    ASSERT_TRUE(stats.has_value());
    EXPECT_EQ(stats->pieces, 2u);
    EXPECT_TRUE(stats->atFork);
    EXPECT_EQ(stats->keptPixels, 5u * 40u);
    EXPECT_EQ(s->stage.x0(), 98);
    EXPECT_EQ(s->stage.y0(), 50);
}

// ---- stem line (stem_line.hpp) ----

struct LineStage {
    Arena arena;
    StemLine stage;
};

std::unique_ptr<LineStage> lineStage(int w, int h) {
    Arena sizing = Arena::sizing();
    StemLine probe;
    EXPECT_TRUE(probe.configure({}, w, h, sizing).has_value());
    auto s = std::make_unique<LineStage>(LineStage{std::move(*Arena::create(sizing.used())), {}});
    EXPECT_TRUE(s->stage.configure({}, w, h, s->arena).has_value());
    return s;
}

TEST(StemCloseStemLine, ASlantedStemGivesItsLineAtTheReferenceDepthWithTheTopFirst) {
    // A band 7 px wide from (40, 10) down to (70, 110) in a box whose (0, 0) is colour (100, 50).
    constexpr int kBw = 120, kBh = 130;
    std::vector<std::uint8_t> mask(kBw * kBh, 0);
    for (int y = 10; y <= 110; ++y) {
        const double cx = 40.0 + 0.3 * (y - 10);
        for (int x = 0; x < kBw; ++x) {
            if (std::abs(x - cx) <= 3.0) mask[static_cast<std::size_t>(y * kBw + x)] = 1;
        }
    }
    CameraModel colour;
    colour.intrinsics = {320, 240, 300.0, 300.0, 159.5, 119.5, {0, 0, 0, 0, 0}};
    auto s = lineStage(kBw, kBh);
    PickingLine line;
    StemLine2d image;
    auto stats = s->stage.process(ConstLabelView::packed(mask.data(), kBw, kBh), 100, 50, colour,
                                  180.0f, line, image);
    ASSERT_TRUE(stats.has_value()) << stats.error().message();
    ASSERT_TRUE(stats->fitted);
    EXPECT_GT(stats->skeletonPixels, 90u);
    // The ends on the band's centre line, within the thinning's shortening (half the width).
    const auto onCentre = [](const Eigen::Vector2f& p) {
        return 140.0 + 0.3 * (static_cast<double>(p.y()) - 60.0);
    };
    EXPECT_NEAR(image.top_px.x(), onCentre(image.top_px), 1.0);
    EXPECT_NEAR(image.bottom_px.x(), onCentre(image.bottom_px), 1.0);
    EXPECT_NEAR(image.top_px.y(), 60.0, 4.0);
    EXPECT_NEAR(image.bottom_px.y(), 160.0, 4.0);
    EXPECT_LT(image.top_px.y(), image.bottom_px.y());
    // 3D: every point at the reference depth; direction bottom -> top.
    EXPECT_FLOAT_EQ(line.p0_mm.z(), 180.0f);
    EXPECT_FLOAT_EQ(line.p1_mm.z(), 180.0f);
    EXPECT_EQ(line.pickingPoint_mm, line.p1_mm);
    const Eigen::Vector3f expected = -Eigen::Vector3f(0.3f, 1.0f, 0.0f).normalized();
    EXPECT_GT(line.direction.dot(expected), 0.9995f);
    EXPECT_GT(line.confidence, 0.99f);
    EXPECT_EQ(line.support, stats->skeletonPixels);
}

TEST(StemCloseStemLine, TooFewPixelsGiveNoLineAndABadDepthAnError) {
    std::vector<std::uint8_t> mask(20 * 20, 0);
    for (int y = 5; y < 9; ++y) mask[static_cast<std::size_t>(y * 20 + 10)] = 1;
    CameraModel colour;
    colour.intrinsics = {320, 240, 300.0, 300.0, 159.5, 119.5, {0, 0, 0, 0, 0}};
    auto s = lineStage(20, 20);
    PickingLine line;
    StemLine2d image;
    auto stats = s->stage.process(ConstLabelView::packed(mask.data(), 20, 20), 0, 0, colour, 150.0f,
                                  line, image);
    ASSERT_TRUE(stats.has_value());
    EXPECT_FALSE(stats->fitted);
    auto bad = s->stage.process(ConstLabelView::packed(mask.data(), 20, 20), 0, 0, colour, 0.0f,
                                line, image);
    EXPECT_FALSE(bad.has_value());
}

// ---- the pipeline ----

struct Pipeline {
    Arena arena;
    segmentation::LabelInstances source;
    StemClosePipeline pipeline;
};

std::unique_ptr<Pipeline> pipelineFor(const CloseScene& scene, const StemCloseParams& params = {}) {
    Arena sizing = Arena::sizing();
    segmentation::LabelInstances probeSource;
    StemClosePipeline probe;
    EXPECT_TRUE(probeSource.configure(scene.colourWidth, scene.colourHeight, sizing).has_value());
    const Status st =
        probe.configure(params, scene.depth, scene.colour, scene.colourFromDepth, sizing);
    EXPECT_TRUE(st.has_value()) << (st ? "" : st.error().message());
    auto p = std::make_unique<Pipeline>(
        Pipeline{std::move(*Arena::create(sizing.used())), segmentation::LabelInstances(), {}});
    EXPECT_TRUE(p->source.configure(scene.colourWidth, scene.colourHeight, p->arena).has_value());
    EXPECT_TRUE(
        p->pipeline.configure(params, scene.depth, scene.colour, scene.colourFromDepth, p->arena)
            .has_value());
    EXPECT_EQ(p->arena.used(), sizing.used());
    return p;
}

Expected<StemCloseResult> runOn(Pipeline& p, const CloseScene& scene) {
    auto inst = p.source.process(ConstColourView{}, scene.labelView());
    if (!inst) return std::unexpected(inst.error());
    return p.pipeline.process(scene.depthView(), *inst);
}

// The centre bunch (stem 5 px wide from row 10 to its fork at rows 90-110), a second fork lower in
// its fruits, and a neighbour bunch to the left with its own fork; objects at 150 mm, a wall at
// 450 mm behind.
CloseScene twoBunches() {
    CloseScene scene = CloseScene::make(320, 240, 300.0);
    scene.bunch(160, 10, 100, 5, 10, 40);
    scene.fill(150, 160, 160, 170, kLabelStemBifurcation);
    scene.bunch(50, 40, 90, 5, 8, 30);
    scene.render(150.0, 450);
    return scene;
}

TEST(StemClosePipeline, FindsTheCentreBunchsStemLinePickingPointAndReference) {
    const CloseScene scene = twoBunches();
    auto p = pipelineFor(scene);
    auto r = runOn(*p, scene);
    ASSERT_TRUE(r.has_value()) << r.error().message();
    ASSERT_TRUE(r->found()) << stemCloseFailure(r->flags);
    EXPECT_EQ(r->bunches, 2u);
    EXPECT_EQ(r->forks, 3u);
    EXPECT_EQ(r->forksInside, 2u);
    EXPECT_FLOAT_EQ(r->reference_px.x(), 160.0f);
    EXPECT_FLOAT_EQ(r->reference_px.y(), 100.0f);  // the upper fork, not the one in the fruits
    EXPECT_NEAR(r->referenceZ_mm, 150.0f, 0.5f);  // the fork's samples, not the wall past its edges
    EXPECT_GT(r->depthSamples, 10u);
    EXPECT_EQ(r->flags & kStemCloseBroken, 0);
    // The line: x = 160 to a pixel, its top within the thinning's shortening of the stem's top.
    EXPECT_NEAR(r->image.top_px.x(), 160.0f, 1.0f);
    EXPECT_NEAR(r->image.bottom_px.x(), 160.0f, 1.0f);
    EXPECT_NEAR(r->image.top_px.y(), 10.0f, 3.0f);
    EXPECT_NEAR(r->image.bottom_px.y(), 89.0f, 3.0f);
    // 3D, depth camera frame: the picking point is the top end at the fork's depth.
    const Eigen::Vector3d top = scene.pointAt(160.0, 10.0, 150.0);
    EXPECT_LT((r->line.pickingPoint_mm.cast<double>() - top).norm(), 3.0 * 150.0 / 300.0 + 0.3);
    EXPECT_EQ(r->line.pickingPoint_mm, r->line.p1_mm);
    EXPECT_LT(r->line.direction.y(), -0.9999f);  // bottom -> top: up is -y
    EXPECT_GT(r->line.confidence, 0.99f);
    const Eigen::Vector3d ref = scene.pointAt(160.0, 100.0, 150.0);
    EXPECT_LT((r->reference_mm.cast<double>() - ref).norm(), 0.6);
    // The stem mask is the bunch above the fork's top row (90).
    EXPECT_EQ(p->pipeline.stemY0(), 10);
    EXPECT_EQ(p->pipeline.stemMask().height(), 80);
}

TEST(StemClosePipeline, AtCloseRangeOn1280x720ThePickingPointIsHalfAStemWidthBelowItsTop) {
    // D435i-like: colour 1280x720 (f 910), depth 848x480 (f 425); a 24 px stem from row 40 to
    // its fork at rows 270-390, 150 mm away.
    CloseScene scene = CloseScene::make(1280, 720, 910.0, 848, 480, 425.0);
    scene.bunch(640, 40, 330, 24, 60, 220);
    scene.bunch(150, 120, 380, 20, 50, 180);
    scene.render(150.0, 450);
    auto p = pipelineFor(scene);
    auto r = runOn(*p, scene);
    ASSERT_TRUE(r.has_value()) << r.error().message();
    ASSERT_TRUE(r->found()) << stemCloseFailure(r->flags);
    EXPECT_NEAR(r->image.top_px.x(), 639.5f, 1.0f);
    EXPECT_NEAR(r->image.bottom_px.x(), 639.5f, 1.0f);
    // Thinning stops about half the width (12 px) inside each end of the stem (rows 40-269).
    EXPECT_NEAR(r->image.top_px.y(), 40.0f + 12.0f, 3.0f);
    EXPECT_NEAR(r->image.bottom_px.y(), 269.0f - 12.0f, 3.0f);
    const Eigen::Vector3d top = scene.pointAt(639.5, 52.0, 150.0);
    EXPECT_LT((r->line.pickingPoint_mm.cast<double>() - top).norm(), 3.0 * 150.0 / 910.0 + 0.2);
    EXPECT_NEAR(r->referenceZ_mm, 150.0f, 0.5f);
}

TEST(StemClosePipeline, ReportsEachNotFoundReasonAsAFlag) {
    {
        CloseScene empty = CloseScene::make(320, 240, 300.0);
        empty.render(150.0, 450);
        auto p = pipelineFor(empty);
        auto r = runOn(*p, empty);
        ASSERT_TRUE(r.has_value());
        EXPECT_EQ(r->flags & kStemCloseFailures, kStemCloseNoBunch);
        EXPECT_STREQ(stemCloseFailure(r->flags), "no bunch");
    }
    {
        CloseScene noFork = CloseScene::make(320, 240, 300.0);
        noFork.fill(158, 10, 162, 100, kLabelBunch);
        noFork.disc(160, 140, 40, kLabelBunch);
        noFork.render(150.0, 450);
        auto p = pipelineFor(noFork);
        auto r = runOn(*p, noFork);
        ASSERT_TRUE(r.has_value());
        EXPECT_EQ(r->flags & kStemCloseFailures, kStemCloseNoFork);
        EXPECT_EQ(r->bunch, 0);
    }
    {
        // The fork at the bunch's top: nothing above it.
        CloseScene top = CloseScene::make(320, 240, 300.0);
        top.fill(150, 10, 170, 30, kLabelStemBifurcation);
        top.disc(160, 75, 45, kLabelBunch);
        top.render(150.0, 450);
        auto p = pipelineFor(top);
        auto r = runOn(*p, top);
        ASSERT_TRUE(r.has_value());
        EXPECT_EQ(r->flags & kStemCloseFailures, kStemCloseEmptyStem);
        EXPECT_GT(r->referenceZ_mm, 0.0f);  // the reference point is still measured
    }
    {
        CloseScene noDepth = twoBunches();
        std::fill(noDepth.depthImage.begin(), noDepth.depthImage.end(), std::uint16_t{0});
        auto p = pipelineFor(noDepth);
        auto r = runOn(*p, noDepth);
        ASSERT_TRUE(r.has_value());
        EXPECT_EQ(r->flags & kStemCloseFailures, kStemCloseNoDepth);
        EXPECT_STREQ(stemCloseFailure(r->flags), "no depth on the main bifurcate stem");
    }
    {
        // A stem taller than the configured stem box: no line, said so.
        const CloseScene scene = twoBunches();
        StemCloseParams small;
        small.maxStemHeight_px = 50;
        auto p = pipelineFor(scene, small);
        auto r = runOn(*p, scene);
        ASSERT_TRUE(r.has_value());
        EXPECT_EQ(r->flags & kStemCloseFailures, kStemCloseTooLarge);
        EXPECT_TRUE(r->lineStats.tooLarge);
        EXPECT_STREQ(stemCloseFailure(r->flags), "stem larger than the configured stem box");
    }
    {
        // Depth beyond the close-shot working range (the far survey's distance) is no depth here.
        CloseScene far = twoBunches();
        far.render(900.0, 0);
        auto p = pipelineFor(far);
        auto r = runOn(*p, far);
        ASSERT_TRUE(r.has_value());
        EXPECT_EQ(r->flags & kStemCloseFailures, kStemCloseNoDepth);
    }
}

TEST(StemClosePipeline, AForkOutsideTheBunchFromAModelMaskIsNotItsMainFork) {
    // Model-style instances (own planes): the fork overlaps the bunch but its centre is outside.
    CloseScene scene = CloseScene::make(320, 240, 300.0);
    scene.render(150.0, 450);
    auto bunch = OwnMask::box(320, 240, 150, 60, 170, 200);
    auto fork = OwnMask::box(320, 240, 140, 40, 155, 70);  // centre (147.5, 55): outside
    const InstanceMask bunches[1] = {bunch->instance()};
    const InstanceMask forks[1] = {fork->instance()};
    auto p = pipelineFor(scene);
    auto r = p->pipeline.process(scene.depthView(), segmentation::Instances{bunches, forks, 0});
    ASSERT_TRUE(r.has_value());
    EXPECT_EQ(r->flags & kStemCloseFailures, kStemCloseNoFork);
    EXPECT_STREQ(stemCloseFailure(r->flags), "no bifurcate stem inside the bunch");
}

TEST(StemClosePipeline, ABrokenStemKeepsItsLongerSectionAndSaysSo) {
    // The model gives one bunch mask whose stem is cut at rows 40-45 (the label map would split
    // it into two instances; a model's mask keeps them together).
    CloseScene scene = CloseScene::make(320, 240, 300.0);
    scene.bunch(160, 10, 100, 5, 10, 40);
    scene.render(150.0, 450);
    auto bunch = OwnMask::box(320, 240, 158, 10, 162, 39);
    bunch->add(158, 46, 162, 89);
    bunch->add(150, 90, 170, 122);
    bunch->add(130, 123, 190, 200);
    auto fork = OwnMask::box(320, 240, 150, 90, 170, 110);
    const InstanceMask bunches[1] = {bunch->instance()};
    const InstanceMask forks[1] = {fork->instance()};
    auto p = pipelineFor(scene);
    auto r = p->pipeline.process(scene.depthView(), segmentation::Instances{bunches, forks, 0});
    ASSERT_TRUE(r.has_value());
    ASSERT_TRUE(r->found()) << stemCloseFailure(r->flags);
    EXPECT_NE(r->flags & kStemCloseBroken, 0);
    EXPECT_EQ(r->stemMask.pieces, 2u);
    EXPECT_NEAR(r->image.top_px.y(), 46.0f, 3.0f);
    EXPECT_NEAR(r->image.top_px.x(), 160.0f, 1.0f);
}

TEST(StemClosePipeline, RefusesADepthImageOfTheWrongSize) {
    const CloseScene scene = twoBunches();
    auto p = pipelineFor(scene);
    auto inst = p->source.process(ConstColourView{}, scene.labelView());
    ASSERT_TRUE(inst.has_value());
    auto r = p->pipeline.process(
        ConstDepthView::packed(scene.depthImage.data(), scene.depthWidth - 2, scene.depthHeight),
        *inst);
    EXPECT_FALSE(r.has_value());
}

TEST(StemClosePipeline, AllocatesNothingOver300FramesAfterWarmUp) {
    const CloseScene scene = twoBunches();
    CloseScene noDepth = twoBunches();
    std::fill(noDepth.depthImage.begin(), noDepth.depthImage.end(), std::uint16_t{0});
    auto p = pipelineFor(scene);
    ASSERT_TRUE(runOn(*p, scene).has_value());
    test::AllocationGuard guard;
    std::uint32_t found = 0;
    for (int i = 0; i < 300; ++i) {
        auto r = runOn(*p, i % 3 == 2 ? noDepth : scene);
        ASSERT_TRUE(r.has_value());
        found += r->found() ? 1u : 0u;
    }
    EXPECT_EQ(guard.total(), 0u);
    EXPECT_EQ(found, 200u);
}

}  // namespace
}  // namespace pickline::pipelines
