// Google Benchmark of the litchi image stages on synthetic twig scenes (8 curved 3-px twigs with
// side branches and fruit bunches): each stage alone on the previous stage's real output, and the
// chain. Run: build/<dir>/tests/algorithms/skeleton/pickline_skeleton_bench
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <memory>

#include "algorithms/core/arena.hpp"
#include "algorithms/morphology/fruitless_twig_filter.hpp"
#include "algorithms/morphology/hole_fill.hpp"
#include "algorithms/skeleton/branch_pruning.hpp"
#include "algorithms/skeleton/burr_removal.hpp"
#include "algorithms/skeleton/zhang_suen.hpp"
#include "tests/algorithms/skeleton/synthetic_twigs.hpp"

namespace pickline {
namespace {

using test::TestImage;

template <typename Stage, typename Params>
void mustConfigure(Stage& stage, const Params& params, int w, int h, Arena& arena) {
    if (!stage.configure(params, w, h, arena)) {
        std::fprintf(stderr, "configure failed\n");
        std::abort();
    }
}

// Every stage configured for one size, with each stage's input prepared from the real chain.
struct Chain {
    Arena arena;
    morphology::HoleFill holeFill;
    morphology::FruitlessTwigFilter twigFilter;
    skeleton::ZhangSuenThinning thinning;
    skeleton::ZhangSuenReference thinningReference;
    skeleton::BurrRemoval burrRemoval;
    skeleton::BranchPruning pruning;
    skeleton::BranchPruning pruningWhole;  // whole-region searches, for comparison
    TestImage labels, filled, twigs, skeleton, deburred, pruned;

    Chain(int w, int h, Arena a) : arena(std::move(a)) {
        mustConfigure(holeFill, morphology::HoleFillParams{}, w, h, arena);
        mustConfigure(twigFilter, morphology::FruitlessTwigParams{}, w, h, arena);
        mustConfigure(thinning, skeleton::ZhangSuenParams{}, w, h, arena);
        mustConfigure(thinningReference, skeleton::ZhangSuenParams{}, w, h, arena);
        mustConfigure(burrRemoval, skeleton::BurrRemovalParams{}, w, h, arena);
        mustConfigure(pruning, skeleton::BranchPruningParams{}, w, h, arena);
        skeleton::BranchPruningParams whole;
        whole.boundedSearch = false;
        mustConfigure(pruningWhole, whole, w, h, arena);
        test::TwigSceneParams scene;
        scene.width = w;
        scene.height = h;
        labels = test::makeTwigScene(scene);
        filled = twigs = skeleton = deburred = pruned = TestImage(w, h);
        run();
    }
    void run() {
        (void)holeFill.process(labels.view(), filled.view());
        (void)twigFilter.process(filled.view(), twigs.view());
        (void)thinning.process(twigs.view(), skeleton.view());
        (void)burrRemoval.process(skeleton.view(), deburred.view());
        (void)pruning.process(deburred.view(), pruned.view());
    }
};

Chain& chainFor(int w, int h) {
    static std::unique_ptr<Chain> small;
    static std::unique_ptr<Chain> large;
    std::unique_ptr<Chain>& slot = (w == 512) ? small : large;
    if (!slot) {
        auto arena = Arena::create(std::size_t{256} << 20);
        if (!arena) std::abort();
        slot = std::make_unique<Chain>(w, h, std::move(*arena));
    }
    return *slot;
}

void setCounters(benchmark::State& state, const TestImage& out) {
    int n = 0;
    for (const auto v : out.pixels) n += v != 0;
    state.counters["out_px"] = n;
}

void BM_HoleFill(benchmark::State& state) {
    Chain& c = chainFor(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
    for (auto _ : state) benchmark::DoNotOptimize(c.holeFill.process(c.labels.view(), c.filled.view()));
}
void BM_FruitlessTwigFilter(benchmark::State& state) {
    Chain& c = chainFor(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
    for (auto _ : state) benchmark::DoNotOptimize(c.twigFilter.process(c.filled.view(), c.twigs.view()));
    setCounters(state, c.twigs);
}
void BM_ZhangSuenFast(benchmark::State& state) {
    Chain& c = chainFor(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
    for (auto _ : state) benchmark::DoNotOptimize(c.thinning.process(c.twigs.view(), c.skeleton.view()));
    setCounters(state, c.skeleton);
}
void BM_ZhangSuenReference(benchmark::State& state) {
    Chain& c = chainFor(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
    TestImage out(c.twigs.width, c.twigs.height);
    for (auto _ : state) benchmark::DoNotOptimize(c.thinningReference.process(c.twigs.view(), out.view()));
}
void BM_BurrRemoval(benchmark::State& state) {
    Chain& c = chainFor(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
    for (auto _ : state) benchmark::DoNotOptimize(c.burrRemoval.process(c.skeleton.view(), c.deburred.view()));
    setCounters(state, c.deburred);
}
void BM_BranchPruning(benchmark::State& state) {
    Chain& c = chainFor(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
    for (auto _ : state) benchmark::DoNotOptimize(c.pruning.process(c.deburred.view(), c.pruned.view()));
    setCounters(state, c.pruned);
    state.counters["branch_points"] = c.pruning.stats().branchPoints;
    state.counters["visited"] = static_cast<double>(c.pruning.stats().pixelsVisited);
    state.counters["met"] = c.pruning.stats().searchesMet;
}
void BM_BranchPruningWholeRegionSearch(benchmark::State& state) {
    Chain& c = chainFor(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
    TestImage out(c.deburred.width, c.deburred.height);
    for (auto _ : state) benchmark::DoNotOptimize(c.pruningWhole.process(c.deburred.view(), out.view()));
    setCounters(state, out);
    state.counters["visited"] = static_cast<double>(c.pruningWhole.stats().pixelsVisited);
}
// A long one-pixel trunk across a 1280x720 frame with a short side branch every 20 px: the case
// where a whole-region search per branch point costs the trunk's length each time.
TestImage trunkWithSideBranches() {
    TestImage image(1280, 720);
    int y = 360;
    for (int x = 10; x < 1270; ++x) {
        if (x % 7 == 0) y += ((x / 140) % 2 == 0) ? 1 : -1;  // a gentle zigzag with diagonal steps
        image.at(x, y) = 1;
        if (x % 20 == 0) {
            const int length = 5 + (x * 7) % 20;
            const int dir = (x / 20) % 2 == 0 ? 1 : -1;
            for (int i = 1; i <= length; ++i) image.at(x + i / 3, y + dir * i) = 1;
        }
    }
    return image;
}

void pruneTrunk(benchmark::State& state, bool bounded) {
    static const TestImage trunk = trunkWithSideBranches();
    auto arena = Arena::create(std::size_t{64} << 20);
    if (!arena) std::abort();
    skeleton::BranchPruning pruning;
    skeleton::BranchPruningParams params;
    params.boundedSearch = bounded;
    mustConfigure(pruning, params, trunk.width, trunk.height, *arena);
    TestImage out(trunk.width, trunk.height);
    for (auto _ : state) benchmark::DoNotOptimize(pruning.process(trunk.view(), out.view()));
    setCounters(state, out);
    state.counters["branch_points"] = pruning.stats().branchPoints;
    state.counters["visited"] = static_cast<double>(pruning.stats().pixelsVisited);
}
void BM_BranchPruningLongTrunk(benchmark::State& state) { pruneTrunk(state, true); }
void BM_BranchPruningLongTrunkWholeRegionSearch(benchmark::State& state) { pruneTrunk(state, false); }

void BM_WholeChain(benchmark::State& state) {
    Chain& c = chainFor(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
    for (auto _ : state) c.run();
    setCounters(state, c.pruned);
}

#define PICKLINE_SIZES ->Args({512, 424})->Args({1280, 720})->Unit(benchmark::kMicrosecond)
BENCHMARK(BM_HoleFill) PICKLINE_SIZES;
BENCHMARK(BM_FruitlessTwigFilter) PICKLINE_SIZES;
BENCHMARK(BM_ZhangSuenFast) PICKLINE_SIZES;
BENCHMARK(BM_ZhangSuenReference) PICKLINE_SIZES;
BENCHMARK(BM_BurrRemoval) PICKLINE_SIZES;
BENCHMARK(BM_BranchPruning) PICKLINE_SIZES;
BENCHMARK(BM_BranchPruningWholeRegionSearch) PICKLINE_SIZES;
BENCHMARK(BM_WholeChain) PICKLINE_SIZES;
BENCHMARK(BM_BranchPruningLongTrunk)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_BranchPruningLongTrunkWholeRegionSearch)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace pickline

BENCHMARK_MAIN();
