// Host-only harness (not a ctest test): runs LitchiBranchPipeline on a replay folder with the
// folder's truth labels and writes the targets JSON lines pickline-evaluate reads
// (REPLAY-FORMAT.md "Targets"), with per-stage times in stage_us. Until the firmware's
// litchi_branch profile is available this is how the pipeline is scored on generated scenes.
//
//   pickline-litchi-branch-replay --replay DIR --targets-out FILE [--frames N]
//                                 [--dump-dir DIR] [--repeat N] [--geometry grid|depth]
//                                 [--scale N] [--point-radius N] [--no-thick] [--core-mm F]
//
// --dump-dir writes each frame's intermediate maps (aligned, filled, skeleton) as PNGs, the label
// maps scaled by 60 so that classes are visible. --repeat runs each frame N times and reports the
// median time of each stage (the first run's targets are written).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "algorithms/core/labels.hpp"
#include "algorithms/pipelines/litchi_branch/litchi_branch_pipeline.hpp"
#include "drivers/image_io/png.hpp"
#include "drivers/replay/replay_format.hpp"

namespace {

using Clock = std::chrono::steady_clock;

struct StageClock {
    static constexpr int kMaxStages = 16;
    const char* names[kMaxStages] = {};
    double us[kMaxStages] = {};
    int count = 0;
    Clock::time_point started;
    const char* current = nullptr;

    void reset() {
        count = 0;
    }
};

void beginStage(void* context, const char* stage) {
    auto* c = static_cast<StageClock*>(context);
    c->current = stage;
    c->started = Clock::now();
}

void endStage(void* context) {
    auto* c = static_cast<StageClock*>(context);
    const double us =
        std::chrono::duration<double, std::micro>(Clock::now() - c->started).count();
    if (c->count < StageClock::kMaxStages) {
        c->names[c->count] = c->current;
        c->us[c->count] = us;
        ++c->count;
    }
}

nlohmann::json vec(const Eigen::Vector3f& v) { return {v.x(), v.y(), v.z()}; }

double median(std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

void writeScaled(const std::string& path, pickline::ConstLabelView view, int scale) {
    std::vector<std::uint8_t> buf(view.pixelCount());
    for (int y = 0; y < view.height(); ++y) {
        for (int x = 0; x < view.width(); ++x) {
            buf[static_cast<std::size_t>(y * view.width() + x)] =
                static_cast<std::uint8_t>(std::min(255, view.at(x, y) * scale));
        }
    }
    (void)pickline::writePngGrey8(
        path.c_str(), pickline::ConstLabelView::packed(buf.data(), view.width(), view.height()));
}

int usage() {
    std::fprintf(stderr,
                 "usage: pickline-litchi-branch-replay --replay DIR --targets-out FILE "
                 "[--frames N] [--dump-dir DIR] [--repeat N]\n");
    return 2;
}

}  // namespace

int main(int argc, char** argv) {
    std::string replay, targetsOut, dumpDir;
    int maxFrames = -1;
    int repeat = 1;
    pickline::pipelines::LitchiBranchParams params;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (i + 1 >= argc && a != "--no-thick") return usage();
        if (a == "--replay") replay = argv[++i];
        else if (a == "--targets-out") targetsOut = argv[++i];
        else if (a == "--frames") maxFrames = std::atoi(argv[++i]);
        else if (a == "--dump-dir") dumpDir = argv[++i];
        else if (a == "--repeat") repeat = std::max(1, std::atoi(argv[++i]));
        else if (a == "--geometry") {
            const std::string g = argv[++i];
            params.geometry = g == "depth" ? pickline::pipelines::LitchiBranchGeometry::kDepthAligned
                                           : pickline::pipelines::LitchiBranchGeometry::kColourGrid;
        } else if (a == "--scale") params.grid.scale = std::atoi(argv[++i]);
        else if (a == "--point-radius") params.pointRadius = std::atoi(argv[++i]);
        else if (a == "--no-thick") { params.removeThickBranches = false; --i; }
        else if (a == "--core-mm") params.thickBranches.coreHalfWidth_mm = std::strtof(argv[++i], nullptr);
        else return usage();
    }
    if (replay.empty() || targetsOut.empty()) return usage();

    auto manifest = pickline::readManifest(replay);
    if (!manifest) {
        std::fprintf(stderr, "%s\n", manifest.error().message());
        return 1;
    }
    auto calibration = pickline::readCalibration(replay + "/" + manifest->calibration);
    if (!calibration) {
        std::fprintf(stderr, "%s\n", calibration.error().message());
        return 1;
    }
    const auto& depthI = calibration->depth.intrinsics;
    const auto& colourI = calibration->colour.intrinsics;

    auto arena = pickline::Arena::create(256u << 20);
    if (!arena) return 1;
    pickline::pipelines::LitchiBranchPipeline pipeline;
    if (auto s = pipeline.configure(params, calibration->depth, calibration->colour,
                                    calibration->colourFromDepth, *arena);
        !s) {
        std::fprintf(stderr, "configure: %s\n", s.error().message());
        return 1;
    }
    auto reader = pickline::PngReader::create(*arena, 16u << 20,
                                              pickline::PngReader::scratchBytesFor(colourI.width));
    if (!reader) return 1;

    std::vector<std::uint16_t> depth(static_cast<std::size_t>(depthI.width * depthI.height));
    std::vector<std::uint8_t> labels(static_cast<std::size_t>(colourI.width * colourI.height));
    std::vector<pickline::PickingLine> lines(64);
    std::ofstream out(targetsOut);
    StageClock clock;
    pickline::pipelines::StageHooks hooks{&clock, beginStage, endStage};
    std::vector<std::vector<double>> stageTimes;  // per stage, over frames (median of repeats)
    std::vector<const char*> stageNames;
    std::vector<double> totals;

    int done = 0;
    for (const auto& f : manifest->frames) {
        if (maxFrames >= 0 && done >= maxFrames) break;
        ++done;
        nlohmann::json line = {{"frame", f.index}, {"t_us", f.t_us}, {"profile", "litchi_branch"}};
        auto dv = pickline::Grey16View::packed(depth.data(), depthI.width, depthI.height);
        auto lv = pickline::LabelView::packed(labels.data(), colourI.width, colourI.height);
        pickline::Status loaded = reader->readGrey16((replay + "/" + f.depth).c_str(), dv);
        if (loaded) loaded = reader->readGrey8((replay + "/" + f.labels).c_str(), lv);
        if (!loaded) {
            line["status"] = "error";
            line["error"] = loaded.error().message();
            out << line.dump() << "\n";
            continue;
        }
        std::vector<std::vector<double>> runs;
        pickline::Expected<pickline::pipelines::LitchiBranchReport> report;
        std::uint32_t fitted = 0;
        for (int r = 0; r < repeat; ++r) {
            clock.reset();
            report = pipeline.process(dv, lv, lines, hooks);
            if (!report) break;
            if (r == 0) fitted = report->lines.fitted;
            if (runs.size() < static_cast<std::size_t>(clock.count)) runs.resize(static_cast<std::size_t>(clock.count));
            for (int s = 0; s < clock.count; ++s) runs[static_cast<std::size_t>(s)].push_back(clock.us[s]);
        }
        if (!report) {
            line["status"] = "error";
            line["error"] = report.error().message();
            out << line.dump() << "\n";
            continue;
        }
        line["status"] = "ok";
        nlohmann::json jl = nlohmann::json::array();
        for (std::uint32_t i = 0; i < fitted; ++i) {
            const auto& l = lines[i];
            jl.push_back({{"id", i},
                          {"p0_mm", vec(l.p0_mm)},
                          {"p1_mm", vec(l.p1_mm)},
                          {"picking_point_mm", vec(l.pickingPoint_mm)},
                          {"direction", vec(l.direction)},
                          {"confidence", l.confidence},
                          {"support", l.support}});
        }
        line["lines"] = jl;
        nlohmann::json st = nlohmann::json::object();
        double total = 0.0;
        if (stageTimes.size() < runs.size()) stageTimes.resize(runs.size());
        for (std::size_t s = 0; s < runs.size(); ++s) {
            const double m = median(runs[s]);
            st[clock.names[s]] = static_cast<long long>(m + 0.5);
            stageTimes[s].push_back(m);
            if (stageNames.size() <= s) stageNames.push_back(clock.names[s]);
            total += m;
        }
        totals.push_back(total);
        line["stage_us"] = st;
        out << line.dump() << "\n";
        const auto& c = report->clustering;
        std::fprintf(stderr,
                     "frame %d: skeleton %u px, points %u, K %u eps %.1f minPts %u clusters %u "
                     "(%s), lines %u, %.0f us\n",
                     f.index, report->skeletonPixels, report->points.added, c.chosenK, c.eps_mm,
                     c.minPts, c.clusterCount, pickline::clustering::adaptiveStatusName(c.status),
                     fitted, total);
        if (!dumpDir.empty()) {
            char name[64];
            std::snprintf(name, sizeof name, "/%06d", f.index);
            writeScaled(dumpDir + name + ".aligned.png", pipeline.alignedLabels(), 60);
            writeScaled(dumpDir + name + ".filled.png", pipeline.filledLabels(), 60);
            writeScaled(dumpDir + name + ".skeleton.png", pipeline.skeleton(), 255);
        }
    }
    std::fprintf(stderr, "median per frame over %d frames (median of %d runs each):\n", done,
                 repeat);
    for (std::size_t s = 0; s < stageNames.size(); ++s) {
        std::fprintf(stderr, "  %-16s %9.1f us\n", stageNames[s], median(stageTimes[s]));
    }
    std::fprintf(stderr, "  %-16s %9.1f us\n", "total", median(totals));
    return 0;
}
