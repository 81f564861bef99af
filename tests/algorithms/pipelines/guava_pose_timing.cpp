// Host-only harness (not a ctest test): times GuavaPosePipeline::process on replay folders with the
// folders' truth labels, after segmentation (registration to poses), on the calling thread.
//
//   pickline-guava-pose-timing --replay DIR [--replay DIR ...] [--repeat N] [--centre METHOD]
//
// Every frame's depth and labels are decoded first, then each frame runs N times (default 5);
// a frame's time is the median of its runs. Reported per frame: thread CPU time (the figure for
// "one core", which other processes on a loaded machine do not inflate) and wall time.
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "algorithms/pipelines/guava_pose/guava_pose_pipeline.hpp"
#include "drivers/image_io/png.hpp"
#include "drivers/replay/replay_format.hpp"

namespace {

double threadCpu_us() {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) * 1e6 + static_cast<double>(t.tv_nsec) * 1e-3;
}

double wall_us() {
    return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
}

double quantile(std::vector<double> v, double q) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    const auto k = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5);
    return v[k];
}

// Thread CPU time per stage through the pipeline's hooks, summed over a frame's runs.
struct StageCpu {
    static constexpr int kMax = 16;
    const char* names[kMax] = {};
    double us[kMax] = {};
    int count = 0;
    int current = -1;
    double started = 0.0;
};

void beginStage(void* context, const char* stage) {
    auto* c = static_cast<StageCpu*>(context);
    int k = 0;
    while (k < c->count && std::string(c->names[k]) != stage) ++k;
    if (k == c->count && c->count < StageCpu::kMax) c->names[c->count++] = stage;
    c->current = k < StageCpu::kMax ? k : -1;
    c->started = threadCpu_us();
}

void endStage(void* context) {
    auto* c = static_cast<StageCpu*>(context);
    if (c->current >= 0) c->us[c->current] += threadCpu_us() - c->started;
}

struct Frame {
    std::vector<std::uint16_t> depth;
    std::vector<std::uint8_t> labels;
};

int usage() {
    std::fprintf(stderr, "usage: pickline-guava-pose-timing --replay DIR [--replay DIR ...] [--repeat N] "
                         "[--centre bounding_box|sphere_fit|ransac_sphere]\n");
    return 2;
}

void report(const char* what, const std::vector<double>& v) {
    std::printf("  %-10s median %8.0f  p90 %8.0f  p99 %8.0f  max %8.0f  mean %8.0f us\n", what,
                quantile(v, 0.5), quantile(v, 0.9), quantile(v, 0.99), quantile(v, 1.0),
                v.empty() ? 0.0 : [&] { double s = 0; for (double x : v) s += x; return s / static_cast<double>(v.size()); }());
}

}  // namespace

int main(int argc, char** argv) {
    std::vector<std::string> replays;
    int repeat = 5;
    pickline::pipelines::GuavaPoseParams params;
    params.registration.minDepth_mm = 500.0;  // board/host-replay/guava.toml
    params.registration.maxDepth_mm = 1200.0;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (i + 1 >= argc) return usage();
        if (a == "--replay") replays.emplace_back(argv[++i]);
        else if (a == "--repeat") repeat = std::max(1, std::atoi(argv[++i]));
        else if (a == "--centre") {
            const std::string c = argv[++i];
            if (c == "bounding_box") params.centre = pickline::pipelines::FruitCentreMethod::kBoundingBox;
            else if (c == "ransac_sphere") params.centre = pickline::pipelines::FruitCentreMethod::kRansacSphere;
            else if (c == "sphere_fit") params.centre = pickline::pipelines::FruitCentreMethod::kSphereFit;
            else return usage();
        } else return usage();
    }
    if (replays.empty()) return usage();

    std::vector<double> cpu, wall;
    StageCpu stages;
    const pickline::pipelines::StageHooks hooks{&stages, beginStage, endStage};
    std::size_t runs = 0;
    std::size_t frames = 0;
    std::size_t fruits = 0;
    for (const std::string& replay : replays) {
        auto manifest = pickline::readManifest(replay);
        if (!manifest) { std::fprintf(stderr, "%s\n", manifest.error().message()); return 1; }
        auto calibration = pickline::readCalibration(replay + "/" + manifest->calibration);
        if (!calibration) { std::fprintf(stderr, "%s\n", calibration.error().message()); return 1; }
        const auto& di = calibration->depth.intrinsics;
        const auto& ci = calibration->colour.intrinsics;
        auto arena = pickline::Arena::create(256u << 20);
        if (!arena) return 1;
        pickline::pipelines::GuavaPosePipeline pipeline;
        if (auto s = pipeline.configure(params, calibration->depth, calibration->colour,
                                        calibration->colourFromDepth, *arena); !s) {
            std::fprintf(stderr, "configure: %s\n", s.error().message());
            return 1;
        }
        auto reader = pickline::PngReader::create(*arena, 16u << 20, pickline::PngReader::scratchBytesFor(ci.width));
        if (!reader) return 1;
        std::vector<Frame> loaded;
        for (const auto& f : manifest->frames) {
            Frame fr{std::vector<std::uint16_t>(static_cast<std::size_t>(di.width * di.height)),
                     std::vector<std::uint8_t>(static_cast<std::size_t>(ci.width * ci.height))};
            auto dv = pickline::Grey16View::packed(fr.depth.data(), di.width, di.height);
            auto lv = pickline::LabelView::packed(fr.labels.data(), ci.width, ci.height);
            pickline::Status ok = reader->readGrey16((replay + "/" + f.depth).c_str(), dv);
            if (ok) ok = reader->readGrey8((replay + "/" + f.labels).c_str(), lv);
            if (!ok) { std::fprintf(stderr, "%s\n", ok.error().message()); return 1; }
            loaded.push_back(std::move(fr));
        }
        std::vector<pickline::FruitPose> out(params.maxFruits);
        for (const Frame& fr : loaded) {
            const auto dv = pickline::ConstDepthView::packed(fr.depth.data(), di.width, di.height);
            const auto lv = pickline::ConstLabelView::packed(fr.labels.data(), ci.width, ci.height);
            std::vector<double> c, w;
            for (int r = 0; r < repeat; ++r) {
                const double c0 = threadCpu_us();
                const double w0 = wall_us();
                auto result = pipeline.process(dv, lv, out, hooks);
                ++runs;
                w.push_back(wall_us() - w0);
                c.push_back(threadCpu_us() - c0);
                if (!result) { std::fprintf(stderr, "%s\n", result.error().message()); return 1; }
                if (r == 0) fruits += result->fruits;
            }
            cpu.push_back(quantile(c, 0.5));
            wall.push_back(quantile(w, 0.5));
            ++frames;
        }
    }
    std::printf("guava_pose after segmentation: %zu frames, %zu fruits, median of %d runs per frame\n",
                frames, fruits, repeat);
    report("thread CPU", cpu);
    report("wall", wall);
    std::printf("  thread CPU per stage, mean over all runs:\n");
    for (int k = 0; k < stages.count; ++k) {
        std::printf("    %-16s %8.0f us\n", stages.names[k], stages.us[k] / static_cast<double>(runs));
    }
    return 0;
}
