// Google Benchmark of the close shot on a synthetic 1280x720 close view (D435i-like: colour
// 1280x720 at f = 910 px, depth 848x480 at f = 425 px): the centre bunch 150 mm away with a 24 px
// stem above a 121 px bifurcate stem and a fruit disc of 220 px radius, a neighbour bunch, a wall
// at 450 mm. Cases: the instance split of the label map, the pipeline after it, and the whole shot
// (both); with --dnn-model MODEL also that segmenter on the 1280x720 colour image, so that a shot
// with segmentation is the sum (the demo model has no bunch / bifurcate-stem classes: its time
// stands for a segmenter of that input size, its labels are not used).
// Run: build/<dir>/tests/algorithms/pipelines/pickline_stem_close_bench [--dnn-model
// models/seg/demo-seg.onnx]
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "algorithms/pipelines/stem_close/stem_close_pipeline.hpp"
#include "algorithms/segmentation/dnn/dnn_segmenter.hpp"
#include "algorithms/segmentation/label_instances.hpp"
#include "tests/algorithms/pipelines/stem_close_scene.hpp"

namespace pickline {
namespace {

[[noreturn]] void die(const char* what, const Error& e) {
    std::fprintf(stderr, "%s: %s\n", what, e.message());
    std::exit(1);
}

struct Shot {
    test::CloseScene scene = test::CloseScene::make(1280, 720, 910.0, 848, 480, 425.0);
    Arena arena = std::move(*Arena::create(1));
    std::size_t sourceBytes = 0;  // arena bytes of the instance source, then of the pipeline
    std::size_t pipelineBytes = 0;
    segmentation::LabelInstances source;
    pipelines::StemClosePipeline pipeline;

    Shot() {
        scene.bunch(640, 40, 330, 24, 60, 220);
        scene.bunch(150, 120, 380, 20, 50, 180);
        scene.render(150.0, 450);
        Arena sizing = Arena::sizing();
        segmentation::LabelInstances probeSource;
        pipelines::StemClosePipeline probe;
        if (auto s = probeSource.configure(1280, 720, sizing); !s) die("instances", s.error());
        sourceBytes = sizing.used();
        if (auto s = probe.configure({}, scene.depth, scene.colour, scene.colourFromDepth, sizing);
            !s) {
            die("stem_close", s.error());
        }
        pipelineBytes = sizing.used() - sourceBytes;
        arena = std::move(*Arena::create(sizing.used()));
        if (auto s = source.configure(1280, 720, arena); !s) die("instances", s.error());
        if (auto s =
                pipeline.configure({}, scene.depth, scene.colour, scene.colourFromDepth, arena);
            !s) {
            die("stem_close", s.error());
        }
    }
};

Shot& shot() {
    static Shot s;
    return s;
}

void instances(benchmark::State& state) {
    Shot& s = shot();
    for (auto _ : state) {
        auto r = s.source.process(ConstColourView{}, s.scene.labelView());
        if (!r) die("instances", r.error());
        benchmark::DoNotOptimize(r->bunches.data());
    }
    state.counters["arena_MiB"] = static_cast<double>(s.sourceBytes) / (1024.0 * 1024.0);
}

void pipelineOnly(benchmark::State& state) {
    Shot& s = shot();
    auto inst = s.source.process(ConstColourView{}, s.scene.labelView());
    if (!inst) die("instances", inst.error());
    std::uint32_t support = 0;
    for (auto _ : state) {
        auto r = s.pipeline.process(s.scene.depthView(), *inst);
        if (!r) die("stem_close", r.error());
        if (!r->found()) {
            state.SkipWithError(pipelines::stemCloseFailure(r->flags));
            return;
        }
        support = r->line.support;
    }
    state.counters["line_px"] = support;
    state.counters["arena_MiB"] = static_cast<double>(s.pipelineBytes) / (1024.0 * 1024.0);
}

void wholeShot(benchmark::State& state) {
    Shot& s = shot();
    for (auto _ : state) {
        auto inst = s.source.process(ConstColourView{}, s.scene.labelView());
        if (!inst) die("instances", inst.error());
        auto r = s.pipeline.process(s.scene.depthView(), *inst);
        if (!r) die("stem_close", r.error());
        benchmark::DoNotOptimize(r->line.p0_mm.data());
    }
}

void dnnSegment(benchmark::State& state, std::string model) {
    auto seg = segmentation::DnnSegmenter::load(model);
    if (!seg) die("dnn", seg.error());
    Arena sizing = Arena::sizing();
    if (auto s = seg->configure(1280, 720, sizing); !s) die("dnn", s.error());
    Arena arena = std::move(*Arena::create(sizing.used()));
    if (auto s = seg->configure(1280, 720, arena); !s) die("dnn", s.error());
    std::vector<Rgb8> colour(1280 * 720);
    for (std::size_t i = 0; i < colour.size(); ++i) {
        colour[i] = Rgb8{static_cast<std::uint8_t>(i * 7), static_cast<std::uint8_t>(i / 1280), 90};
    }
    std::vector<std::uint8_t> labels(colour.size());
    for (auto _ : state) {
        const Status s = seg->segment(ConstColourView::packed(colour.data(), 1280, 720),
                                      LabelView::packed(labels.data(), 1280, 720));
        if (!s) die("dnn", s.error());
    }
}

}  // namespace
}  // namespace pickline

int main(int argc, char** argv) {
    std::string model;
    std::vector<char*> rest;
    for (int i = 0; i < argc; ++i) {
        if (std::strcmp(argv[i], "--dnn-model") == 0 && i + 1 < argc) {
            model = argv[++i];
            continue;
        }
        rest.push_back(argv[i]);
    }
    int n = static_cast<int>(rest.size());
    benchmark::RegisterBenchmark("stem_close/instances/1280x720", pickline::instances)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark("stem_close/pipeline/1280x720", pickline::pipelineOnly)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark("stem_close/shot/1280x720", pickline::wholeShot)
        ->Unit(benchmark::kMillisecond);
    if (!model.empty()) {
        benchmark::RegisterBenchmark("dnn_segment/1280x720", pickline::dnnSegment, model)
            ->Unit(benchmark::kMillisecond);
    }
    benchmark::Initialize(&n, rest.data());
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
