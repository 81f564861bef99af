// pickline-bench: the per-stage and per-profile suites (Google Benchmark) on this machine, the same
// on the board. Usage:
//   pickline-bench [--replay DIR]... [--scenes DIR] [--config FILE] [--iterations N] [--write-workloads DIR]
//                  [--dnn-model FILE.onnx]... [benchmark flags]
// --replay     replay folders for the frame-stage and whole-profile suites (repeatable); without
//              one, litchi (Kinect V2 and D435i), guava and citrus scenes are rendered into
//              --scenes (default /tmp/pickline-bench-scenes) unless they are there already
// --write-workloads  writes the workloads and pickline's results on them as .npy files for
//              tools/bench/peers.py, then exits
// --config     the whole-profile suites take their parameters from FILE (e.g.
//              /etc/pickline/pickline.toml on a board), else from the built-in defaults
// --dnn-model  the DNN segmenter suites (dnn_segment/, dnn_forward/) on this model, its card
//              beside it (repeatable; e.g. tests/data/dnn/tiny_seg.onnx, models/seg/demo-seg.onnx)
// --iterations exactly N iterations per benchmark (for instruction counts by difference)
// Google Benchmark's own flags (--benchmark_filter, --benchmark_out, ...) pass through.
#include <benchmark/benchmark.h>

#include <sys/stat.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "tools/bench/stage_benchmarks.hpp"
#include "tools/scenegen/replay_writer.hpp"
#include "tools/scenegen/scene_params.hpp"

namespace {

bool exists(const std::string& path) {
    struct stat st{};
    return ::stat(path.c_str(), &st) == 0;
}

struct DefaultScene {
    const char* crop;
    const char* sensor;
};
constexpr DefaultScene kDefaultScenes[] = {
    {"litchi", "kinect-v2"}, {"litchi", "d435i"}, {"guava", "kinect-v2"},
    {"guava", "d435i"},      {"citrus", "kinect-v2"}, {"citrus", "d435i"}};
constexpr int kDefaultFrames = 8;
constexpr std::uint64_t kDefaultSeed = 31337;  // not a seed the tests or the scored scenes use

// Renders the default scenes that are not in `root` yet; returns their folders.
std::vector<std::string> defaultReplays(const std::string& root) {
    std::vector<std::string> dirs;
    ::mkdir(root.c_str(), 0755);
    for (const auto& s : kDefaultScenes) {
        const std::string dir = root + "/" + s.crop + "-" + s.sensor;
        if (!exists(dir + "/manifest.json")) {
            auto crop = pickline::scenegen::parseCrop(s.crop);
            auto sensor = pickline::scenegen::parseSensor(s.sensor);
            if (!crop || !sensor) continue;
            std::fprintf(stderr, "pickline-bench: rendering %s (%d frames)\n", dir.c_str(), kDefaultFrames);
            auto st = pickline::scenegen::writeReplay(pickline::scenegen::defaultSceneParams(*crop, *sensor),
                                                      kDefaultSeed, kDefaultFrames, dir);
            if (!st) {
                std::fprintf(stderr, "pickline-bench: %s: %s\n", dir.c_str(), st.error().message());
                continue;
            }
        }
        dirs.push_back(dir);
    }
    return dirs;
}

}  // namespace

int main(int argc, char** argv) {
    std::vector<std::string> replays;
    std::vector<std::string> models;
    std::string scenes = "/tmp/pickline-bench-scenes";
    std::string workloads;
    std::string filter;
    std::vector<char*> rest = {argv[0]};
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        const bool hasValue = i + 1 < argc;
        if (a == "--replay" && hasValue) replays.emplace_back(argv[++i]);
        else if (a == "--dnn-model" && hasValue) models.emplace_back(argv[++i]);
        else if (a == "--scenes" && hasValue) scenes = argv[++i];
        else if (a == "--write-workloads" && hasValue) workloads = argv[++i];
        else if (a == "--config" && hasValue) pickline::bench::setProfileConfig(argv[++i]);
        else if (a == "--iterations" && hasValue) pickline::bench::setFixedIterations(std::atoi(argv[++i]));
        else if (a == "--help" || a == "-h") {
            std::printf("usage: pickline-bench [--replay DIR]... [--scenes DIR] [--config FILE] [--iterations N] [--write-workloads DIR] "
                        "[--dnn-model FILE.onnx]... [--benchmark_filter=REGEX] [--benchmark_out=FILE --benchmark_out_format=json]\n");
            return 0;
        } else {
            if (a.rfind("--benchmark_filter=", 0) == 0) filter = a.substr(std::strlen("--benchmark_filter="));
            rest.push_back(argv[i]);
        }
    }
    if (!workloads.empty()) {
        ::mkdir(workloads.c_str(), 0755);
        if (!pickline::bench::writeWorkloads(workloads)) {
            std::fprintf(stderr, "pickline-bench: could not write the workloads into %s\n", workloads.c_str());
            return 1;
        }
        std::printf("workloads written to %s\n", workloads.c_str());
        return 0;
    }
    int n = static_cast<int>(rest.size());
    benchmark::Initialize(&n, rest.data());
    if (benchmark::ReportUnrecognizedArguments(n, rest.data())) return 2;
    // Scenes are rendered unless the filter plainly selects other suites only: it names neither
    // the frame nor the profile suites and has no wildcard or negation that could take them in.
    const bool wantsFrames = filter.empty() || filter == "all" || filter.find("profile") != std::string::npos ||
                             filter.find("litchi_stage") != std::string::npos || filter.find('*') != std::string::npos ||
                             filter.front() == '-';
    if (replays.empty() && wantsFrames) replays = defaultReplays(scenes);
    pickline::bench::registerStageBenchmarks();
    pickline::bench::registerSegmenterBenchmarks(models);
    pickline::bench::registerProfileBenchmarks(replays);
    const std::size_t ran = benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    if (ran == 0) {
        std::fprintf(stderr, "pickline-bench: no benchmark matched the filter\n");
        return 1;
    }
    return pickline::bench::benchmarkFailures() == 0 ? 0 : 1;
}
