#include "tools/bench/stage_benchmarks.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "algorithms/clustering/adaptive_dbscan.hpp"
#include "algorithms/clustering/dbscan.hpp"
#include "algorithms/clustering/density_peaks.hpp"
#include "algorithms/clustering/euclidean_clustering.hpp"
#include "algorithms/clustering/grid_index.hpp"
#include "algorithms/core/labels.hpp"
#include "algorithms/core/point_cloud.hpp"
#include "algorithms/core/random.hpp"
#include "algorithms/detection/yolo_decoder.hpp"
#include "algorithms/fitting/pca_line.hpp"
#include "algorithms/fitting/ransac_segments.hpp"
#include "algorithms/morphology/fruitless_twig_filter.hpp"
#include "algorithms/morphology/hole_fill.hpp"
#include "algorithms/pipelines/bunch_survey/bunch_boxes.hpp"
#include "algorithms/registration/depth_registration.hpp"
#include "algorithms/segmentation/dnn/dnn_segmenter.hpp"
#include "algorithms/skeleton/branch_pruning.hpp"
#include "algorithms/skeleton/burr_removal.hpp"
#include "algorithms/skeleton/zhang_suen.hpp"
#include "drivers/replay/replay_source.hpp"
#include "firmware/app/profile_registry.hpp"
#include "firmware/app/profile_settings.hpp"
#include "firmware/app/segmenter_registry.hpp"
#include "firmware/app/command_line.hpp"
#include "firmware/app/frame_targets.hpp"
#include "firmware/config/config.hpp"
#include "tools/bench/npy_file.hpp"
#include "tools/bench/stage_fixture.hpp"
#include "tools/bench/workloads.hpp"

namespace pickline::bench {

namespace {

std::string& configPath() {
    static std::string path;
    return path;
}

const WorkloadSpec& spec(const char* name) {
    for (const auto& s : workloadSpecs()) {
        if (std::string(s.name) == name) return s;
    }
    std::fprintf(stderr, "pickline-bench: no workload %s\n", name);
    std::exit(1);
}

Cloud makeCloud(const WorkloadSpec& s) {
    return s.kind == WorkloadSpec::kFruit ? fruitCloud(s.points, kWorkloadSeed) : twigCloud(s.points, kWorkloadSeed);
}

// Copies a workload cloud into a PointCloud carved at configure time.
void fillCloud(const Cloud& c, PointCloud& cloud) {
    cloud.clear();
    for (std::size_t i = 0; i < c.size(); ++i) cloud.push(c.x[i], c.y[i], c.z[i], static_cast<std::uint32_t>(i));
}

// A workload cloud and one label per point, carved beside the stage in its arena.
struct CloudAndLabels {
    PointCloud cloud;
    std::span<std::int32_t> labels;

    Status carve(std::size_t points, Arena& arena) noexcept {
        auto pc = PointCloud::create(arena, points, "bench.cloud");
        if (!pc) return std::unexpected(pc.error());
        cloud = *pc;
        auto l = arena.allocate<std::int32_t>(points, "bench.labels");
        if (!l) return std::unexpected(l.error());
        labels = *l;
        return {};
    }
};

clustering::DbscanParams twigDbscanParams() {
    clustering::DbscanParams p;
    p.eps_mm = kTwigEps_mm;
    p.minPts = kTwigMinSamples;
    p.core.rule = clustering::CoreRule::kAtLeast;  // scikit-learn's min_samples, the peers' rule
    p.core.countSelf = true;
    return p;
}

int& failureCount() {
    static int n = 0;
    return n;
}

void failed(benchmark::State& state, const char* message) {
    ++failureCount();
    std::fprintf(stderr, "pickline-bench: %s\n", message);
    state.SkipWithError(message);
}
void failed(benchmark::State& state, const Error& e) { failed(state, e.message()); }

// ---- clouds --------------------------------------------------------------------------------

void gridBuild(benchmark::State& state, const char* workload) {
    const Cloud c = makeCloud(spec(workload));
    PointCloud cloud;
    clustering::GridIndex grid;
    auto arena = configureTwice("grid_build", [&](Arena& a) -> Status {
        auto pc = PointCloud::create(a, c.size(), "bench.cloud");
        if (!pc) return std::unexpected(pc.error());
        cloud = *pc;
        return grid.configure(c.size(), a);
    });
    fillCloud(c, cloud);
    for (auto _ : state) {
        if (auto s = grid.build(cloud, kTwigEps_mm); !s) return failed(state, s.error());
        benchmark::DoNotOptimize(grid.cellCount());
    }
    state.counters["points"] = static_cast<double>(c.size());
}

// A clustering stage on a workload cloud: configure(arena, points) carves the stage, cluster(cloud,
// labels) runs it once and returns its result (with clusterCount).
template <typename Configure, typename Cluster>
void clusteringSuite(benchmark::State& state, const char* workload, const char* what, Configure&& configure,
                     Cluster&& cluster) {
    const Cloud c = makeCloud(spec(workload));
    CloudAndLabels data;
    auto arena = configureTwice(what, [&](Arena& a) -> Status {
        PICKLINE_TRY(data.carve(c.size(), a));
        return configure(a, c.size());
    });
    fillCloud(c, data.cloud);
    std::uint32_t clusters = 0;
    for (auto _ : state) {
        auto r = cluster(data.cloud, data.labels);
        if (!r) return failed(state, r.error());
        clusters = r->clusterCount;
    }
    state.counters["points"] = static_cast<double>(c.size());
    state.counters["clusters"] = clusters;
}

void dbscanFixed(benchmark::State& state, const char* workload, Kernel kernel) {
    clustering::Dbscan dbscan;
    auto params = twigDbscanParams();
    params.kernel = kernel;
    clusteringSuite(
        state, workload, "dbscan", [&](Arena& a, std::size_t n) { return dbscan.configure(n, a); },
        [&](const PointCloud& cloud, std::span<std::int32_t> labels) { return dbscan.process(cloud, params, labels); });
}

void dbscanAdaptive(benchmark::State& state, const char* workload) {
    const Cloud c = makeCloud(spec(workload));
    CloudAndLabels data;
    PointCloud& cloud = data.cloud;
    clustering::AdaptiveDbscan dbscan;
    std::span<std::int32_t>& labels = data.labels;
    clustering::AdaptiveDbscanParams params;
    params.maxPoints = c.size();
    auto arena = configureTwice("adaptive_dbscan", [&](Arena& a) -> Status {
        PICKLINE_TRY(data.carve(c.size(), a));
        return dbscan.configure(params, a);
    });
    fillCloud(c, cloud);
    std::uint32_t k = 0, clusters = 0;
    for (auto _ : state) {
        auto r = dbscan.process(cloud, labels);
        if (!r) return failed(state, r.error());
        k = r->chosenK;
        clusters = r->clusterCount;
    }
    state.counters["points"] = static_cast<double>(c.size());
    state.counters["K"] = k;
    state.counters["clusters"] = clusters;
}

// A YOLOv5s-sized output (640x640 input, strides 8/16/32: 25200 rows, one class) shaped like a
// trained detector's on a far view: 120 fruits, each with the 8 overlapping rows of its anchors
// and cells over the threshold, every other row below it.
void yoloDecode(benchmark::State& state) {
    constexpr std::size_t kRows = 25200;
    constexpr int kFruits = 120;
    Random rng(kWorkloadSeed);
    std::vector<float> out(kRows * 6);
    for (std::size_t r = 0; r < kRows; ++r) {
        float* row = out.data() + r * 6;
        const auto fruit = static_cast<int>(r % kFruits);
        row[0] = static_cast<float>(40 + (fruit % 12) * 50) + static_cast<float>(rng.uniform(-3.0, 3.0));
        row[1] = static_cast<float>(60 + (fruit / 12) * 55) + static_cast<float>(rng.uniform(-3.0, 3.0));
        row[2] = 30.0f + static_cast<float>(rng.uniform(-4.0, 4.0));
        row[3] = 30.0f + static_cast<float>(rng.uniform(-4.0, 4.0));
        const bool over = r < static_cast<std::size_t>(8 * kFruits);
        row[4] = static_cast<float>(over ? rng.uniform(0.5, 1.0) : rng.uniform(0.0, 0.24));
        row[5] = static_cast<float>(rng.uniform(0.9, 1.0));
    }
    detection::YoloDecoder decoder;
    std::vector<detection::Detection> storage(300);
    FixedVector<detection::Detection> dets{std::span<detection::Detection>(storage)};
    auto arena = configureTwice("yolo_decode", [&](Arena& a) { return decoder.configure(kRows, 1, {}, a); });
    const detection::BoxMapping mapping = detection::BoxMapping::fromPlacement(1280, 720, 640, 360, 0, 140);
    detection::YoloDecodeStats stats;
    for (auto _ : state) {
        auto r = decoder.decode(out, mapping, dets);
        if (!r) return failed(state, r.error());
        stats = *r;
    }
    state.counters["candidates"] = stats.candidates;
    state.counters["kept"] = stats.kept;
}

// Fruit centres of a far view: 30 bunches of 4-12 touching fruits (35 mm) at 0.8-1.4 m.
void bunchBoxes(benchmark::State& state) {
    Random rng(kWorkloadSeed);
    std::vector<float> x, y, z;
    for (int b = 0; b < 30; ++b) {
        const double cx = -600.0 + 200.0 * (b % 6), cy = -300.0 + 150.0 * (b / 6), cz = rng.uniform(800.0, 1400.0);
        const int n = 4 + static_cast<int>(rng.below(9));
        for (int i = 0; i < n; ++i) {
            x.push_back(static_cast<float>(cx + 35.0 * (i % 3)));
            y.push_back(static_cast<float>(cy + 35.0 * (i / 3)));
            z.push_back(static_cast<float>(cz + rng.uniform(-5.0, 5.0)));
        }
    }
    pipelines::BunchBoxes boxes;
    pipelines::BunchBoxParams params;
    params.maxFruits = x.size();
    PointCloud cloud;
    std::vector<pipelines::BunchBox> out(64);
    auto arena = configureTwice("bunch_boxes", [&](Arena& a) -> Status {
        auto pc = PointCloud::create(a, x.size(), "bench.centres");
        if (!pc) return std::unexpected(pc.error());
        cloud = *pc;
        return boxes.configure(params, a);
    });
    for (std::size_t i = 0; i < x.size(); ++i) cloud.push(x[i], y[i], z[i], static_cast<std::uint32_t>(i));
    std::uint32_t bunches = 0;
    for (auto _ : state) {
        auto r = boxes.process(cloud, out);
        if (!r) return failed(state, r.error());
        bunches = r->bunches;
    }
    state.counters["fruits"] = static_cast<double>(x.size());
    state.counters["bunches"] = bunches;
}

clustering::EuclideanClusteringParams fruitClusteringParams() {
    clustering::EuclideanClusteringParams p;
    p.tolerance_mm = kFruitTolerance_mm;
    p.minClusterSize = 1;  // every component, as the PCL peer is run
    return p;
}

void euclidean(benchmark::State& state, const char* workload, Kernel kernel) {
    clustering::EuclideanClustering clustering;
    auto params = fruitClusteringParams();
    params.kernel = kernel;
    clusteringSuite(
        state, workload, "euclidean", [&](Arena& a, std::size_t n) { return clustering.configure(n, a); },
        [&](const PointCloud& cloud, std::span<std::int32_t> labels) { return clustering.process(cloud, params, labels); });
}

void pcaLines(benchmark::State& state, const char* workload) {
    const Cloud c = makeCloud(spec(workload));
    CloudAndLabels data;
    PointCloud& cloud = data.cloud;
    clustering::Dbscan dbscan;
    fitting::PcaLineFitter fitter;
    std::span<std::int32_t>& labels = data.labels;
    std::span<PickingLine> lines;
    fitting::PcaLineParams params;
    params.maxClusters = 4096;
    auto arena = configureTwice("pca_lines", [&](Arena& a) -> Status {
        PICKLINE_TRY(data.carve(c.size(), a));
        auto ls = a.allocate<PickingLine>(params.maxClusters, "bench.lines");
        if (!ls) return std::unexpected(ls.error());
        lines = *ls;
        PICKLINE_TRY(dbscan.configure(c.size(), a));
        return fitter.configure(params, a);
    });
    fillCloud(c, cloud);
    auto clustered = dbscan.process(cloud, twigDbscanParams(), labels);
    if (!clustered) return failed(state, clustered.error());
    std::uint32_t fitted = 0;
    for (auto _ : state) {
        auto r = fitter.process(cloud, labels, clustered->clusterCount, lines);
        if (!r) return failed(state, r.error());
        fitted = r->fitted;
    }
    state.counters["points"] = static_cast<double>(c.size());
    state.counters["lines"] = fitted;
}

// Density peaks (citrus paper Sec. 2.2.3) with the paper's parameters on a fruit cloud.
void densityPeaks(benchmark::State& state, const char* workload) {
    clustering::DensityPeaks peaks;
    clustering::DensityPeaksParams params;
    params.maxClusters = 4096;
    clusteringSuite(
        state, workload, "density_peaks",
        [&](Arena& a, std::size_t n) {
            params.maxPoints = n;
            return peaks.configure(params, a);
        },
        [&](const PointCloud& cloud, std::span<std::int32_t> labels) { return peaks.process(cloud, labels); });
}

// RANSAC multiple 3D segments (guava paper Sec. 2.2.3, the guava_pose defaults) on a twig cloud;
// the generator is re-seeded every run, as the profile does every frame.
void ransacSegments(benchmark::State& state, const char* workload) {
    const Cloud c = makeCloud(spec(workload));
    CloudAndLabels data;
    PointCloud& cloud = data.cloud;
    fitting::RansacSegments ransac;
    fitting::RansacSegmentsParams params;
    params.maxPoints = c.size();
    params.maxSegments = 256;
    std::span<fitting::Segment3> segments;
    auto arena = configureTwice("ransac_segments", [&](Arena& a) -> Status {
        PICKLINE_TRY(data.carve(c.size(), a));
        auto out = a.allocate<fitting::Segment3>(params.maxSegments, "bench.segments");
        if (!out) return std::unexpected(out.error());
        segments = *out;
        return ransac.configure(params, a);
    });
    fillCloud(c, cloud);
    std::uint32_t found = 0;
    for (auto _ : state) {
        Random random(kWorkloadSeed);
        auto r = ransac.detect(cloud, random, segments, data.labels);
        if (!r) return failed(state, r.error());
        found = r->segments;
    }
    state.counters["points"] = static_cast<double>(c.size());
    state.counters["segments"] = found;
}

// ---- masks ---------------------------------------------------------------------------------

template <typename Thinning>
void thinning(benchmark::State& state, const char* workload, Kernel kernel) {
    const WorkloadSpec& s = spec(workload);
    const Mask m = twigMask(s.width, s.height, kWorkloadSeed);
    Thinning thin;
    std::vector<std::uint8_t> out(m.pixels.size());
    skeleton::ZhangSuenParams params;
    params.kernel = kernel;
    auto arena = configureTwice("thinning", [&](Arena& a) {
        return thin.configure(params, s.width, s.height, a);
    });
    const auto in = ConstLabelView::packed(m.pixels.data(), s.width, s.height);
    const auto sk = LabelView::packed(out.data(), s.width, s.height);
    for (auto _ : state) {
        if (auto st = thin.process(in, sk); !st) return failed(state, st.error());
        benchmark::ClobberMemory();
    }
    state.counters["deleted"] = thin.stats().deleted;
}

// ---- registration ----------------------------------------------------------------------------

// A Kinect V2 pair (512x424 depth, 1920x1080 colour, Brown-Conrady distortion on both, a 52 mm
// baseline and a small rotation) and a depth frame of a tilted plane 600-1300 mm away with a nearer
// disc, a hole and one pixel in 16 dropped: every branch of the registration (no depth, out of
// range, outside the colour image) is taken. The same on x86_64 and aarch64.
void registration(benchmark::State& state, Kernel kernel) {
    CameraModel depth, colour;
    depth.intrinsics = {512, 424, 365.1, 365.1, 257.3, 205.8, {0.091, -0.271, 0.0005, -0.0003, 0.094}};
    colour.intrinsics = {1920, 1080, 1060.7, 1060.7, 959.5, 539.5, {0.021, -0.034, 0.0002, 0.0001, 0.0}};
    RigidTransform colourFromDepth;
    const double a = 0.01;
    colourFromDepth.rotation << std::sqrt(1 - a * a), 0, a, 0, 1, 0, -a, 0, std::sqrt(1 - a * a);
    colourFromDepth.translation_mm = {52.0, 1.5, -2.0};
    std::vector<std::uint16_t> frame(512u * 424u);
    Random random(kWorkloadSeed);
    for (int v = 0; v < 424; ++v) {
        for (int u = 0; u < 512; ++u) {
            const int du = u - 300, dv = v - 180;
            int z = 600 + u + v / 2;
            if (du * du + dv * dv < 80 * 80) z = 560 + (du + dv) / 3;
            if (du * du + dv * dv < 12 * 12 || random.below(16) == 0) z = 0;
            frame[static_cast<std::size_t>(v * 512 + u)] = static_cast<std::uint16_t>(z);
        }
    }
    const std::vector<std::uint8_t> labels(1920u * 1080u, kLabelTwig);
    registration::DepthRegistration reg;
    registration::RegistrationParams params;
    params.kernel = kernel;
    params.gatherLabels = false;  // as the litchi profile's colour grid runs it
    auto arena = configureTwice("registration", [&](Arena& ar) {
        return reg.configure(params, depth, colour, colourFromDepth, ar);
    });
    const auto in = ConstDepthView::packed(frame.data(), 512, 424);
    const auto l = ConstLabelView::packed(labels.data(), 1920, 1080);
    std::uint32_t valid = 0;
    for (auto _ : state) {
        auto r = reg.process(in, l);
        if (!r) return failed(state, r.error());
        valid = r->valid;
        benchmark::ClobberMemory();
    }
    state.counters["valid"] = valid;
}

// ---- one replayed frame through the litchi image stages -------------------------------------

struct ReplayFrames {
    Calibration calibration;
    std::string crop, sensor, name;
    int colourWidth = 0, colourHeight = 0, depthWidth = 0, depthHeight = 0;
    std::vector<std::vector<Rgb8>> colour;
    std::vector<std::vector<std::uint16_t>> depth;
    std::vector<std::vector<std::uint8_t>> labels;
};

std::string baseName(const std::string& dir) {
    std::string d = dir;
    while (d.size() > 1 && d.back() == '/') d.pop_back();
    const auto slash = d.rfind('/');
    return slash == std::string::npos ? d : d.substr(slash + 1);
}

// Decodes every frame of `dir` (with truth labels) into memory; start-up code.
bool loadFrames(const std::string& dir, ReplayFrames& out) {
    auto source = ReplaySource::open(dir, ReplayOptions{});
    if (!source) {
        std::fprintf(stderr, "pickline-bench: %s\n", source.error().message());
        return false;
    }
    auto arena = Arena::create(64u << 20);
    if (!arena) return false;
    auto format = (*source)->configure(*arena);
    if (!format) {
        std::fprintf(stderr, "pickline-bench: %s\n", format.error().message());
        return false;
    }
    out.calibration = format->calibration;
    out.crop = (*source)->manifest().crop;
    out.sensor = (*source)->manifest().sensor;
    out.name = baseName(dir);
    out.colourWidth = format->colourWidth;
    out.colourHeight = format->colourHeight;
    out.depthWidth = format->depthWidth;
    out.depthHeight = format->depthHeight;
    const std::size_t nc = static_cast<std::size_t>(out.colourWidth) * static_cast<std::size_t>(out.colourHeight);
    const std::size_t nd = static_cast<std::size_t>(out.depthWidth) * static_cast<std::size_t>(out.depthHeight);
    for (;;) {
        std::vector<Rgb8> colour(nc);
        std::vector<std::uint16_t> depth(nd);
        std::vector<std::uint8_t> labels(nc);
        RgbdFrame frame;
        frame.colour = ColourView::packed(colour.data(), out.colourWidth, out.colourHeight);
        frame.depth = DepthView::packed(depth.data(), out.depthWidth, out.depthHeight);
        frame.labels = LabelView::packed(labels.data(), out.colourWidth, out.colourHeight);
        const GrabResult r = (*source)->grab(frame, 0);
        if (r.outcome() == GrabOutcome::kEndOfStream) break;
        if (r.outcome() != GrabOutcome::kFrame || !frame.hasLabels) continue;
        out.colour.push_back(std::move(colour));
        out.depth.push_back(std::move(depth));
        out.labels.push_back(std::move(labels));
    }
    if (out.depth.empty()) {
        std::fprintf(stderr, "pickline-bench: %s: no frame with truth labels\n", dir.c_str());
        return false;
    }
    return true;
}

// The litchi image stages on a real frame, each on the previous stage's output.
struct LitchiStages {
    registration::DepthRegistration registration;
    morphology::HoleFill holeFill;
    morphology::FruitlessTwigFilter twigFilter;
    skeleton::ZhangSuenThinning thinning;
    skeleton::BurrRemoval burrs;
    skeleton::BranchPruning pruning;
    std::unique_ptr<Arena> arena;
    int w = 0, h = 0;
    std::vector<std::uint8_t> filled, twigs, skeleton, deburred, pruned;

    bool setUp(const ReplayFrames& f) {
        w = f.depthWidth;
        h = f.depthHeight;
        const auto& cal = f.calibration;
        arena = configureTwice("litchi stages", [&](Arena& a) -> Status {
            PICKLINE_TRY(registration.configure(registration::RegistrationParams{}, cal.depth, cal.colour,
                                                cal.colourFromDepth, a));
            PICKLINE_TRY(holeFill.configure(morphology::HoleFillParams{}, w, h, a));
            PICKLINE_TRY(twigFilter.configure(morphology::FruitlessTwigParams{}, w, h, a));
            PICKLINE_TRY(thinning.configure(skeleton::ZhangSuenParams{}, w, h, a));
            PICKLINE_TRY(burrs.configure(skeleton::BurrRemovalParams{}, w, h, a));
            return pruning.configure(skeleton::BranchPruningParams{}, w, h, a);
        });
        const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
        for (auto* v : {&filled, &twigs, &skeleton, &deburred, &pruned}) v->assign(n, 0);
        return run(f, 0, 6);
    }
    ConstDepthView depth(const ReplayFrames& f, std::size_t i) const {
        return ConstDepthView::packed(f.depth[i].data(), f.depthWidth, f.depthHeight);
    }
    ConstLabelView labels(const ReplayFrames& f, std::size_t i) const {
        return ConstLabelView::packed(f.labels[i].data(), f.colourWidth, f.colourHeight);
    }
    LabelView view(std::vector<std::uint8_t>& v) const { return LabelView::packed(v.data(), w, h); }
    ConstLabelView cview(const std::vector<std::uint8_t>& v) const { return ConstLabelView::packed(v.data(), w, h); }
    // Runs stages [first, last) of frame i; false on an error.
    bool run(const ReplayFrames& f, int first, int last) {
        for (int s = first; s < last; ++s) {
            Status st;
            switch (s) {
                case 0: {
                    auto r = registration.process(depth(f, 0), labels(f, 0));
                    if (!r) st = std::unexpected(r.error());
                    break;
                }
                case 1: st = holeFill.process(registration.alignedLabels(), view(filled)); break;
                case 2: st = twigFilter.process(cview(filled), view(twigs)); break;
                case 3: st = thinning.process(cview(twigs), view(skeleton)); break;
                case 4: st = burrs.process(cview(skeleton), view(deburred)); break;
                default: st = pruning.process(cview(deburred), view(pruned)); break;
            }
            if (!st) {
                std::fprintf(stderr, "pickline-bench: litchi stage %d: %s\n", s, st.error().message());
                return false;
            }
        }
        return true;
    }
};

std::vector<ReplayFrames>& loadedReplays() {
    static std::vector<ReplayFrames> replays;
    return replays;
}

const char* const kStageNames[] = {"registration", "hole_fill", "fruitless_twig", "thinning", "burr_removal",
                                   "pruning"};

void litchiStage(benchmark::State& state, const ReplayFrames* f, int stage) {
    LitchiStages stages;
    if (!stages.setUp(*f)) {
        return failed(state, "the litchi stages failed on this frame");
    }
    for (auto _ : state) {
        if (!stages.run(*f, stage, stage + 1)) {
            return failed(state, "stage failed");
        }
        benchmark::ClobberMemory();
    }
    state.counters["depth_px"] = static_cast<double>(stages.w) * stages.h;
}

// ---- segmenters ---------------------------------------------------------------------------

// The configuration's segmenter (--config: pipeline.segmenter with its model files) on the
// replay's colour frames, one frame per iteration, as the frame loop calls it.
void segmenterSuite(benchmark::State& state, const ReplayFrames* f, std::shared_ptr<Segmenter> segmenter) {
    std::vector<std::uint8_t> labels(static_cast<std::size_t>(f->colourWidth) * static_cast<std::size_t>(f->colourHeight));
    auto arena = configureTwice(segmenter->description(), [&](Arena& a) -> Status {
        return segmenter->configure(f->colourWidth, f->colourHeight, a);
    });
    const LabelView out = LabelView::packed(labels.data(), f->colourWidth, f->colourHeight);
    std::size_t next = 0;
    for (auto _ : state) {
        const auto colour = ConstColourView::packed(f->colour[next].data(), f->colourWidth, f->colourHeight);
        next = (next + 1) % f->colour.size();
        arena->resetFrame();
        if (auto s = segmenter->segment(colour, out); !s) return failed(state, s.error());
        benchmark::ClobberMemory();
    }
    state.counters["colour_px"] = static_cast<double>(f->colourWidth) * f->colourHeight;
}

// A colour frame of w x h: a smooth gradient with a disc, the same every run.
std::vector<Rgb8> segmenterFrame(int w, int h) {
    std::vector<Rgb8> img(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            const bool disc = (x - w / 3) * (x - w / 3) + (y - h / 3) * (y - h / 3) < (h / 5) * (h / 5);
            img[static_cast<std::size_t>(y * w + x)] =
                disc ? Rgb8{200, 30, 40}
                     : Rgb8{static_cast<std::uint8_t>(60 + 40 * x / w), static_cast<std::uint8_t>(120 + 100 * y / h),
                            static_cast<std::uint8_t>(200 - 120 * y / h)};
        }
    }
    return img;
}

// A DNN model on its own (--dnn-model), apart from any replay: DnnSegmenter::segment() on colour
// frames of w x h (0: the card's input size, so that the resize is a copy) -- resize,
// normalisation, forward pass, decision and upscaling -- or, with forwardOnly, setInput + forward.
void dnnSegment(benchmark::State& state, std::string model, int w, int h, bool forwardOnly) {
    auto seg = segmentation::DnnSegmenter::load(model);
    if (!seg) return failed(state, seg.error());
    if (w == 0) {
        w = seg->card().input.width;
        h = seg->card().input.height;
    }
    auto arena = configureTwice("dnn_segment", [&](Arena& a) -> Status { return seg->configure(w, h, a); });
    const std::vector<Rgb8> colour = segmenterFrame(w, h);
    std::vector<std::uint8_t> labels(colour.size());
    const ConstColourView in = ConstColourView::packed(colour.data(), w, h);
    const LabelView out = LabelView::packed(labels.data(), w, h);
    if (auto s = seg->segment(in, out); !s) return failed(state, s.error());
    for (auto _ : state) {
        const Status s = forwardOnly ? seg->runNet() : seg->segment(in, out);
        if (!s) return failed(state, s.error());
        benchmark::ClobberMemory();
    }
    state.counters["input_px"] = static_cast<double>(seg->card().input.width) * seg->card().input.height;
    state.counters["colour_px"] = static_cast<double>(w) * h;
}

// ---- whole profiles ------------------------------------------------------------------------

const char* profileForCrop(const std::string& crop) {
    if (crop == "litchi") return "litchi_branch";
    if (crop == "guava") return "guava_pose";
    if (crop == "citrus") return "citrus_fruit";
    return nullptr;
}

void wholeProfile(benchmark::State& state, const ReplayFrames* f, const ProfileEntry* entry) {
    ProfileSettings settings;
    const std::vector<SectionBinding> sections = bindProfileSections(settings);
    ParseOptions options;
    options.sections = sections;
    // The profile's parameters: the user's configuration file when given (a board's
    // /etc/pickline/pickline.toml), else the built-in defaults.
    const std::string builtIn = std::string("[pipeline]\nprofile = \"") + entry->name + "\"\nsegmenter = \"truth\"\n";
    auto config = configPath().empty() ? parseConfig(builtIn, "pickline-bench", options)
                                       : loadConfig(configPath().c_str(), sections);
    if (!config) return failed(state, config.error());
    std::unique_ptr<Profile> profile = entry->make(settings);
    FrameTargets targets;
    auto arena = configureTwice(entry->name, [&](Arena& a) -> Status {
        PICKLINE_TRY(profile->configure(*config, f->calibration, a));
        PICKLINE_TRY(targets.lines.configure(256, a, "targets.lines"));
        PICKLINE_TRY(targets.fruits.configure(256, a, "targets.fruits"));
        return targets.bunches.configure(64, a, "targets.bunches");
    });
    const std::size_t frames = f->depth.size();
    std::vector<RgbdFrame> rgbd(frames);
    for (std::size_t i = 0; i < frames; ++i) {
        RgbdFrame& r = rgbd[i];
        r.frameId = static_cast<std::int64_t>(i);
        r.status = FrameStatus::kOk;
        r.hasLabels = true;
        r.colour = ColourView::packed(const_cast<Rgb8*>(f->colour[i].data()), f->colourWidth, f->colourHeight);
        r.depth = DepthView::packed(const_cast<std::uint16_t*>(f->depth[i].data()), f->depthWidth, f->depthHeight);
        r.labels = LabelView::packed(const_cast<std::uint8_t*>(f->labels[i].data()), f->colourWidth, f->colourHeight);
    }
    StageTimer timer;
    std::map<std::string, double> stageSum;
    std::size_t next = 0;
    double outputs = 0.0;
    std::int64_t runs = 0;
    for (auto _ : state) {
        const RgbdFrame& frame = rgbd[next];
        next = (next + 1) % frames;
        targets.clear();
        timer.reset();
        arena->resetFrame();
        if (auto s = profile->process(frame, frame.labels, targets, timer); !s) {
            return failed(state, s.error());
        }
        state.PauseTiming();
        for (int i = 0; i < timer.count(); ++i) stageSum[timer.name(i)] += static_cast<double>(timer.us(i));
        outputs += static_cast<double>(targets.lines.size() + targets.fruits.size());
        ++runs;
        state.ResumeTiming();
    }
    if (runs == 0) return;
    for (const auto& [name, sum] : stageSum) state.counters[name + "_us"] = sum / static_cast<double>(runs);
    state.counters["targets"] = outputs / static_cast<double>(runs);
    state.counters["arena_MiB"] = static_cast<double>(arena->capacity()) / (1024.0 * 1024.0);
}

// The segmenter --config names (null without --config or with `truth`); start-up code, so a
// model that does not load ends the run with its message.
struct ConfiguredSegmenter {
    std::shared_ptr<Segmenter> segmenter;
    const char* kind = "";  // the configuration's name for it: gmm, dnn
};

ConfiguredSegmenter configuredSegmenter() {
    if (configPath().empty()) return {};
    ProfileSettings settings;
    const std::vector<SectionBinding> sections = bindProfileSections(settings);
    auto config = loadConfig(configPath().c_str(), sections);
    if (!config) {
        std::fprintf(stderr, "pickline-bench: %s\n", config.error().message());
        std::exit(1);
    }
    auto made = makeSegmenter(*config, settings);
    if (!made) {
        std::fprintf(stderr, "pickline-bench: %s\n", made.error().message());
        std::exit(1);
    }
    return {std::shared_ptr<Segmenter>(std::move(*made)), segmenterName(config->pipeline.segmenter)};
}

int& fixedIterations() {
    static int n = 0;
    return n;
}

template <typename... Args>
benchmark::internal::Benchmark* add(const std::string& name, Args&&... args) {
    auto* b = benchmark::RegisterBenchmark(name.c_str(), std::forward<Args>(args)...);
    if (fixedIterations() > 0) b->Iterations(fixedIterations());
    return b;
}

}  // namespace

void setFixedIterations(int n) { fixedIterations() = n; }

void setProfileConfig(const std::string& path) { configPath() = path; }

int benchmarkFailures() { return failureCount(); }

void registerStageBenchmarks() {
    for (const char* w : {"twig_800", "twig_5000", "twig_50000"}) {
        add((std::string("grid_build/") + w), gridBuild, w)
            ->Unit(benchmark::kMicrosecond);
        add((std::string("dbscan/") + w), dbscanFixed, w, Kernel::kVector)
            ->Unit(benchmark::kMicrosecond);
        add((std::string("dbscan_scalar/") + w), dbscanFixed, w, Kernel::kScalar)
            ->Unit(benchmark::kMicrosecond);
        add((std::string("pca_lines/") + w), pcaLines, w)
            ->Unit(benchmark::kMicrosecond);
    }
    for (const char* w : {"twig_800", "twig_5000"}) {
        add((std::string("dbscan_adaptive/") + w), dbscanAdaptive, w)
            ->Unit(benchmark::kMicrosecond);
    }
    for (const char* w : {"fruit_20000", "fruit_50000", "fruit_100000"}) {
        add((std::string("euclidean/") + w), euclidean, w, Kernel::kVector)
            ->Unit(benchmark::kMicrosecond);
        add((std::string("euclidean_scalar/") + w), euclidean, w, Kernel::kScalar)
            ->Unit(benchmark::kMicrosecond);
    }
    add("density_peaks/fruit_20000", densityPeaks, "fruit_20000")->Unit(benchmark::kMicrosecond);
    add("yolo_decode/25200x6", yoloDecode)->Unit(benchmark::kMicrosecond);
    add("bunch_boxes/far_view_30", bunchBoxes)->Unit(benchmark::kMicrosecond);
    for (const char* w : {"twig_800", "twig_5000"}) {
        add((std::string("ransac_segments/") + w), ransacSegments, w)->Unit(benchmark::kMicrosecond);
    }
    for (const char* w : {"mask_512x424", "mask_1920x1080"}) {
        add((std::string("thinning/") + w), thinning<skeleton::ZhangSuenThinning>, w,
            Kernel::kVector)
            ->Unit(benchmark::kMicrosecond);
        add((std::string("thinning_scalar/") + w), thinning<skeleton::ZhangSuenThinning>, w,
            Kernel::kScalar)
            ->Unit(benchmark::kMicrosecond);
    }
    add("registration/kinect_v2", registration, Kernel::kVector)->Unit(benchmark::kMicrosecond);
    add("registration_scalar/kinect_v2", registration, Kernel::kScalar)->Unit(benchmark::kMicrosecond);
    add("thinning_reference/mask_512x424", thinning<skeleton::ZhangSuenReference>,
        "mask_512x424", Kernel::kScalar)
        ->Unit(benchmark::kMicrosecond);
}

void registerSegmenterBenchmarks(const std::vector<std::string>& models) {
    for (const std::string& m : models) {
        const std::string name = m.substr(m.rfind('/') + 1);
        add("dnn_segment/" + name + "/input_size", dnnSegment, m, 0, 0, false)->Unit(benchmark::kMicrosecond);
        add("dnn_segment/" + name + "/640x480", dnnSegment, m, 640, 480, false)->Unit(benchmark::kMicrosecond);
        add("dnn_forward/" + name, dnnSegment, m, 0, 0, true)->Unit(benchmark::kMicrosecond);
    }
}

void registerProfileBenchmarks(const std::vector<std::string>& replayDirs) {
    auto& replays = loadedReplays();
    replays.reserve(replayDirs.size());
    for (const auto& dir : replayDirs) {
        ReplayFrames f;
        if (!loadFrames(dir, f)) continue;
        replays.push_back(std::move(f));
    }
    const ConfiguredSegmenter segmenter = configuredSegmenter();
    for (const ReplayFrames& f : replays) {
        if (segmenter.segmenter) {
            add(std::string("segment/") + segmenter.kind + "/" + f.name, segmenterSuite, &f, segmenter.segmenter)
                ->Unit(benchmark::kMillisecond);
        }
        if (f.crop == "litchi") {
            for (int s = 0; s < 6; ++s) {
                const std::string name = std::string("litchi_stage/") + kStageNames[s] + "/" + f.name;
                add(name, litchiStage, &f, s)->Unit(benchmark::kMicrosecond);
            }
        }
        const char* profile = profileForCrop(f.crop);
        const ProfileEntry* entry = profile != nullptr ? findProfile(profile) : nullptr;
        if (entry == nullptr) {
            std::fprintf(stderr, "pickline-bench: %s: no %s profile in this pickline; its profile is not measured\n",
                         f.name.c_str(), profile != nullptr ? profile : f.crop.c_str());
            continue;
        }
        const std::string name = std::string("profile/") + entry->name + "/" + f.name;
        add(name, wholeProfile, &f, entry)->Unit(benchmark::kMillisecond);
    }
}

bool writeWorkloads(const std::string& dir) {
    for (const auto& s : workloadSpecs()) {
        const std::string base = dir + "/" + s.name;
        if (s.kind == WorkloadSpec::kMask) {
            const Mask m = twigMask(s.width, s.height, kWorkloadSeed);
            const std::vector<std::size_t> shape = {static_cast<std::size_t>(s.height),
                                                    static_cast<std::size_t>(s.width)};
            if (!writeNpy(base + ".npy", m.pixels.data(), shape)) return false;
            skeleton::ZhangSuenThinning thin;
            std::vector<std::uint8_t> sk(m.pixels.size());
            auto ta = configureTwice("thinning", [&](Arena& a) {
                return thin.configure(skeleton::ZhangSuenParams{}, s.width, s.height, a);
            });
            if (auto st = thin.process(ConstLabelView::packed(m.pixels.data(), s.width, s.height),
                                       LabelView::packed(sk.data(), s.width, s.height));
                !st) {
                std::fprintf(stderr, "pickline-bench: %s\n", st.error().message());
                return false;
            }
            if (!writeNpy(base + ".pickline_skeleton.npy", sk.data(), shape)) return false;
            continue;
        }
        const Cloud c = makeCloud(s);
        std::vector<float> xyz(c.size() * 3);
        for (std::size_t i = 0; i < c.size(); ++i) {
            xyz[3 * i] = c.x[i];
            xyz[3 * i + 1] = c.y[i];
            xyz[3 * i + 2] = c.z[i];
        }
        if (!writeNpy(base + ".npy", xyz.data(), {c.size(), 3})) return false;
        if (s.kind == WorkloadSpec::kFruit) {
            CloudAndLabels data;
            PointCloud& cloud = data.cloud;
            clustering::EuclideanClustering clustering;
            std::span<std::int32_t>& labels = data.labels;
            auto ea = configureTwice("workload euclidean", [&](Arena& a) -> Status {
                PICKLINE_TRY(data.carve(c.size(), a));
                return clustering.configure(c.size(), a);
            });
            fillCloud(c, cloud);
            auto r = clustering.process(cloud, fruitClusteringParams(), labels);
            if (!r) {
                std::fprintf(stderr, "pickline-bench: %s\n", r.error().message());
                return false;
            }
            if (!writeNpy(base + ".pickline_euclidean.npy", labels.data(), {c.size()})) return false;
            continue;
        }
        // DBSCAN labels and one PCA direction per cluster, for the partition and angle checks.
        CloudAndLabels data;
        PointCloud& cloud = data.cloud;
        clustering::Dbscan dbscan;
        fitting::PcaLineFitter fitter;
        fitting::PcaLineParams lineParams;
        lineParams.maxClusters = 4096;
        lineParams.minSupport = 2;
        std::span<std::int32_t>& labels = data.labels;
        std::span<PickingLine> lines;
        auto ca = configureTwice("workload dbscan", [&](Arena& a) -> Status {
            PICKLINE_TRY(data.carve(c.size(), a));
            auto ls = a.allocate<PickingLine>(lineParams.maxClusters, "bench.lines");
            if (!ls) return std::unexpected(ls.error());
            lines = *ls;
            PICKLINE_TRY(dbscan.configure(c.size(), a));
            return fitter.configure(lineParams, a);
        });
        fillCloud(c, cloud);
        auto r = dbscan.process(cloud, twigDbscanParams(), labels);
        if (!r) {
            std::fprintf(stderr, "pickline-bench: %s\n", r.error().message());
            return false;
        }
        if (!writeNpy(base + ".pickline_dbscan.npy", labels.data(), {c.size()})) return false;
        auto fitted = fitter.process(cloud, labels, r->clusterCount, lines);
        if (!fitted) {
            std::fprintf(stderr, "pickline-bench: %s\n", fitted.error().message());
            return false;
        }
        // Rows: cluster id, direction x, y, z (clusters below minSupport are absent).
        std::vector<float> dirs;
        for (std::uint32_t i = 0; i < fitted->fitted; ++i) {
            dirs.push_back(static_cast<float>(lines[i].clusterId));
            dirs.push_back(lines[i].direction.x());
            dirs.push_back(lines[i].direction.y());
            dirs.push_back(lines[i].direction.z());
        }
        if (!writeNpy(base + ".pickline_lines.npy", dirs.data(), {dirs.size() / 4, 4})) return false;
    }
    return true;
}

}  // namespace pickline::bench
