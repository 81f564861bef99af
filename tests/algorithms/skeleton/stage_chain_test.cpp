// The five stages in a row on synthetic scenes, with each stage's output pinned by a hash: the
// integer algorithms must give these exact masks on every machine (x86_64 and aarch64 alike), and
// a change in any stage's behaviour shows here as a reviewed update of the constants.
#include <gtest/gtest.h>

#include <cstdio>

#include "algorithms/morphology/fruitless_twig_filter.hpp"
#include "algorithms/morphology/hole_fill.hpp"
#include "algorithms/skeleton/branch_pruning.hpp"
#include "algorithms/skeleton/burr_removal.hpp"
#include "algorithms/skeleton/zhang_suen.hpp"
#include "tests/algorithms/skeleton/stage_fixture.hpp"
#include "tests/algorithms/skeleton/synthetic_twigs.hpp"
#include "tests/support/alloc_guard.hpp"

namespace pickline {
namespace {

using test::TestImage;
using test::fnv1a;

struct ChainHashes {
    std::uint64_t filled, twigs, skeleton, deburred, pruned;
};

struct StageChain {
    test::Configured<morphology::HoleFill> holeFill;
    test::Configured<morphology::FruitlessTwigFilter> twigFilter;
    test::Configured<skeleton::ZhangSuenThinning> thinning;
    test::Configured<skeleton::BurrRemoval> burrRemoval;
    test::Configured<skeleton::BranchPruning> pruning;
    TestImage filled, twigs, skeleton, deburred, pruned;

    StageChain(int w, int h)
        : holeFill(test::configureStage<morphology::HoleFill>(morphology::HoleFillParams{}, w, h)),
          twigFilter(test::configureStage<morphology::FruitlessTwigFilter>(morphology::FruitlessTwigParams{}, w, h)),
          thinning(test::configureStage<skeleton::ZhangSuenThinning>(skeleton::ZhangSuenParams{}, w, h)),
          burrRemoval(test::configureStage<skeleton::BurrRemoval>(skeleton::BurrRemovalParams{}, w, h)),
          pruning(test::configureStage<skeleton::BranchPruning>(skeleton::BranchPruningParams{}, w, h)),
          filled(w, h), twigs(w, h), skeleton(w, h), deburred(w, h), pruned(w, h) {}

    bool run(const TestImage& labels) {
        return holeFill.stage.process(labels.view(), filled.view()).has_value() &&
               twigFilter.stage.process(filled.view(), twigs.view()).has_value() &&
               thinning.stage.process(twigs.view(), skeleton.view()).has_value() &&
               burrRemoval.stage.process(skeleton.view(), deburred.view()).has_value() &&
               pruning.stage.process(deburred.view(), pruned.view()).has_value();
    }
    ChainHashes hashes() const {
        return {fnv1a(filled), fnv1a(twigs), fnv1a(skeleton), fnv1a(deburred), fnv1a(pruned)};
    }
};

void expectHashes(const ChainHashes& got, const ChainHashes& want) {
    std::printf("hashes %016llx %016llx %016llx %016llx %016llx\n",
                static_cast<unsigned long long>(got.filled), static_cast<unsigned long long>(got.twigs),
                static_cast<unsigned long long>(got.skeleton), static_cast<unsigned long long>(got.deburred),
                static_cast<unsigned long long>(got.pruned));
    EXPECT_EQ(got.filled, want.filled);
    EXPECT_EQ(got.twigs, want.twigs);
    EXPECT_EQ(got.skeleton, want.skeleton);
    EXPECT_EQ(got.deburred, want.deburred);
    EXPECT_EQ(got.pruned, want.pruned);
}

bool simplePaths(const TestImage& image) {
    for (int y = 0; y < image.height; ++y) {
        for (int x = 0; x < image.width; ++x) {
            if (image.at(x, y) != 0 && test::foregroundNeighbours(image, x, y) > 2) return false;
        }
    }
    return true;
}

TEST(StageChain, KinectSceneGivesTheSameMasksEverywhere) {
    StageChain chain(512, 424);
    ASSERT_TRUE(chain.run(test::makeTwigScene(test::TwigSceneParams{})));
    EXPECT_TRUE(simplePaths(chain.pruned));
    EXPECT_TRUE(test::isSubset(chain.pruned, chain.deburred));
    expectHashes(chain.hashes(), {0x71db5de4da2a104fULL, 0xdc288092a5cf730fULL, 0x0e8126b05e4939ecULL,
                                  0xbaeabebe4d2d6017ULL, 0x3a85570a37a6ab46ULL});
}

TEST(StageChain, D435iSceneGivesTheSameMasksEverywhere) {
    test::TwigSceneParams params;
    params.width = 1280;
    params.height = 720;
    params.seed = 7;
    StageChain chain(1280, 720);
    ASSERT_TRUE(chain.run(test::makeTwigScene(params)));
    EXPECT_TRUE(simplePaths(chain.pruned));
    expectHashes(chain.hashes(), {0xff1e0866691c29f9ULL, 0xd98b0355bd524f04ULL, 0xe2dae15ea509504eULL,
                                  0x7c0de67c52e8eb1dULL, 0xcf921adf56fcd52aULL});
}

// As the litchi pipeline runs them: thinning, burrs and pruning in place on the bounding box of
// the twigs the fruitless-twig filter kept (a strided view into the full mask) give the full
// mask's result, the box framed by the image's own background on every side or none.
TEST(StageChain, LaterStagesOnTheKeptBoxEqualTheFullMask) {
    for (const std::uint64_t seed : {1u, 3u, 11u}) {
        test::TwigSceneParams params;
        params.seed = seed;
        StageChain chain(512, 424);
        ASSERT_TRUE(chain.run(test::makeTwigScene(params)));
        const morphology::FruitlessTwigStats& kept = chain.twigFilter.stage.stats();
        ASSERT_LE(kept.keptX0, kept.keptX1);
        TestImage boxed = chain.twigs;
        const LabelView full = boxed.view();
        const LabelView box = LabelView::unchecked(full.row(kept.keptY0) + kept.keptX0,
                                                   kept.keptX1 - kept.keptX0 + 1,
                                                   kept.keptY1 - kept.keptY0 + 1, full.strideBytes());
        EXPECT_LT(box.pixelCount(), full.pixelCount());  // a box that leaves something out
        ASSERT_TRUE(chain.thinning.stage.process(box, box));
        ASSERT_TRUE(chain.burrRemoval.stage.process(box, box));
        ASSERT_TRUE(chain.pruning.stage.process(box, box));
        EXPECT_EQ(boxed, chain.pruned) << "seed " << seed;
    }
}

TEST(StageChain, AllocatesNothingPerFrameAfterWarmUp) {
    StageChain chain(848, 480);
    test::TwigSceneParams params;
    params.width = 848;
    params.height = 480;
    const TestImage a = test::makeTwigScene(params);
    params.seed = 2;
    const TestImage b = test::makeTwigScene(params);
    ASSERT_TRUE(chain.run(a));
    ASSERT_TRUE(chain.run(b));
    test::AllocationGuard guard;
    for (int frame = 0; frame < 40; ++frame) ASSERT_TRUE(chain.run(frame % 2 == 0 ? a : b));
    EXPECT_EQ(guard.total(), 0u);
}

}  // namespace
}  // namespace pickline
