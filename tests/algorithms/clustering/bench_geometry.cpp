// Benchmarks of the litchi geometric stages: registration (Kinect v2 512x424 -> 1920x1080), grid
// build, k-NN, DBSCAN and the whole adaptive DBSCAN, on skeleton-like clouds of 800 (the paper's
// typical image), 5 000 and 50 000 points; PCA lines on the adaptive result.
//   build/<dir>/tests/algorithms/clustering/pickline_clustering_bench --benchmark_repetitions=5
//     --benchmark_report_aggregates_only=true
#include <vector>

#include <benchmark/benchmark.h>

#include "algorithms/clustering/adaptive_dbscan.hpp"
#include "algorithms/clustering/dbscan.hpp"
#include "algorithms/clustering/grid_index.hpp"
#include "algorithms/core/labels.hpp"
#include "algorithms/fitting/pca_line.hpp"
#include "algorithms/registration/depth_registration.hpp"
#include "tests/algorithms/clustering/skeleton_cloud.hpp"

namespace pickline {
namespace {

struct CloudArena {
    Arena arena;
    PointCloud cloud;
    explicit CloudArena(std::size_t points, std::size_t bytes)
        : arena(std::move(*Arena::create(bytes))) {
        cloud = *PointCloud::create(arena, points, "cloud");
        test::makeSkeletonCloud({.points = points, .branches = static_cast<int>(points / 100 > 8 ? points / 100 : 8),
                                 .seed = 1}, cloud);
    }
};

void BM_Registration(benchmark::State& state) {
    CameraModel depth;
    depth.intrinsics = {512, 424, 365.0, 365.0, 256.0, 212.0, {0.09, -0.27, 0.0, 0.0, 0.09}};
    CameraModel colour;
    colour.intrinsics = {1920, 1080, 1060.0, 1060.0, 960.0, 540.0, {0.02, -0.03, 0.0, 0.0, 0.0}};
    RigidTransform t;
    t.translation_mm = {52.0, 0.0, 0.0};
    auto arena = *Arena::create(16u << 20);
    registration::DepthRegistration reg;
    if (!reg.configure({}, depth, colour, t, arena)) state.SkipWithError("configure");
    std::vector<std::uint16_t> d(512 * 424);
    Random rng(3);
    for (auto& v : d) v = static_cast<std::uint16_t>(400 + rng.below(1000));
    std::vector<std::uint8_t> labels(1920 * 1080);
    for (auto& v : labels) v = static_cast<std::uint8_t>(rng.below(3));
    const auto dv = ConstDepthView::packed(d.data(), 512, 424);
    const auto lv = ConstLabelView::packed(labels.data(), 1920, 1080);
    for (auto _ : state) {
        auto r = reg.process(dv, lv);
        benchmark::DoNotOptimize(r);
    }
}
BENCHMARK(BM_Registration)->Unit(benchmark::kMillisecond);

void BM_GridBuild(benchmark::State& state) {
    const auto n = static_cast<std::size_t>(state.range(0));
    CloudArena c(n, 64u << 20);
    clustering::GridIndex grid;
    if (!grid.configure(n, c.arena)) state.SkipWithError("configure");
    for (auto _ : state) {
        auto s = grid.build(c.cloud, 10.0f);
        benchmark::DoNotOptimize(s);
    }
}
BENCHMARK(BM_GridBuild)->Arg(800)->Arg(5000)->Arg(50000)->Unit(benchmark::kMicrosecond);

void BM_Knn100AllPoints(benchmark::State& state) {
    const auto n = static_cast<std::size_t>(state.range(0));
    CloudArena c(n, 64u << 20);
    clustering::GridIndex grid;
    if (!grid.configure(n, c.arena) || !grid.build(c.cloud, 40.0f)) state.SkipWithError("build");
    std::vector<float> d2(100);
    std::vector<std::uint32_t> idx(100);
    for (auto _ : state) {
        for (std::uint32_t i = 0; i < n; ++i) grid.nearest(i, 100, d2.data(), idx.data());
        benchmark::DoNotOptimize(d2.data());
    }
}
BENCHMARK(BM_Knn100AllPoints)->Arg(800)->Arg(5000)->Arg(50000)->Unit(benchmark::kMillisecond);

void BM_Dbscan(benchmark::State& state) {
    const auto n = static_cast<std::size_t>(state.range(0));
    CloudArena c(n, 64u << 20);
    clustering::Dbscan dbscan;
    if (!dbscan.configure(n, c.arena)) state.SkipWithError("configure");
    std::vector<std::int32_t> labels(n);
    for (auto _ : state) {
        auto r = dbscan.process(c.cloud, {15.0f, 10, {}}, labels);
        benchmark::DoNotOptimize(r);
    }
}
BENCHMARK(BM_Dbscan)->Arg(800)->Arg(5000)->Arg(50000)->Unit(benchmark::kMillisecond);

void BM_AdaptiveDbscan(benchmark::State& state) {
    const auto n = static_cast<std::size_t>(state.range(0));
    CloudArena c(n, 256u << 20);
    clustering::AdaptiveDbscan adaptive;
    clustering::AdaptiveDbscanParams params;
    params.maxPoints = n;
    if (!adaptive.configure(params, c.arena)) state.SkipWithError("configure");
    std::vector<std::int32_t> labels(n);
    std::uint32_t chosenK = 0, clusters = 0;
    for (auto _ : state) {
        auto r = adaptive.process(c.cloud, labels);
        if (!r) {
            state.SkipWithError(r.error().message());
            break;
        }
        chosenK = r->chosenK;
        clusters = r->clusterCount;
    }
    state.counters["K"] = chosenK;
    state.counters["clusters"] = clusters;
}
BENCHMARK(BM_AdaptiveDbscan)->Arg(800)->Arg(5000)->Arg(50000)->Unit(benchmark::kMillisecond);

void BM_PcaLines(benchmark::State& state) {
    const auto n = static_cast<std::size_t>(state.range(0));
    CloudArena c(n, 256u << 20);
    clustering::Dbscan dbscan;
    fitting::PcaLineFitter fitter;
    if (!dbscan.configure(n, c.arena) || !fitter.configure({.maxClusters = 4096}, c.arena)) {
        state.SkipWithError("configure");
    }
    std::vector<std::int32_t> labels(n);
    auto r = dbscan.process(c.cloud, {15.0f, 10, {}}, labels);
    std::vector<PickingLine> lines(4096);
    for (auto _ : state) {
        auto s = fitter.process(c.cloud, labels, r->clusterCount, lines);
        benchmark::DoNotOptimize(s);
    }
}
BENCHMARK(BM_PcaLines)->Arg(800)->Arg(5000)->Arg(50000)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace pickline
