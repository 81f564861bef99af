// Host-only harness (not a ctest test): runs LitchiBranchPipeline on a replay folder with the
// folder's truth labels and writes the targets JSON lines pickline-evaluate reads
// (REPLAY-FORMAT.md "Targets"), with per-stage times in stage_us. Until the firmware's
// litchi_branch profile is available this is how the pipeline is scored on generated scenes.
//
//   pickline-litchi-branch-replay --replay DIR --targets-out FILE [--frames N]
//                                 [--dump-dir DIR] [--repeat N] [--geometry grid|depth]
//                                 [--scale N] [--point-radius N] [--no-thick] [--core-mm F]
//                                 [--diagnose] [--nearest-points] [--spacing-mm F] [--outlier-mm F]
//                                 [--min-path-mm F] [--max-k N] [--min-support N]
//                                 [--cpu-time] [--plain-kernels] [--fruit-radius N]
//                                 [--min-contribution F] [--min-length-mm F] [--max-length-mm F]
//                                 [--fruit-end-mm F] [--fruit-samples N]
//
// --diagnose follows every visible fruit-bearing branch of the truth (instances.png, truth.json)
// through the stages on the intermediate maps: twig cells in the grid labels, after thick-branch
// removal, after the fruitless-twig rule, skeleton cells after pruning, 3D points, and whether a
// line's cluster is mostly its points; and names what each line's cluster lies on (fruit-bearing
// branch, main branch or fruitless twig, or no object). kColourGrid only.
//
// --dump-dir writes each frame's intermediate maps (aligned, filled, skeleton; with --diagnose
// also kept, the twig mask after the fruitless-twig rule) as PNGs, the label
// maps scaled by 60 so that classes are visible. --repeat runs each frame N times and reports the
// median time of each stage (the first run's targets are written).
#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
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

// --cpu-time: the thread's CPU time instead of the wall clock, for a machine that other jobs load
// (time spent descheduled is left out; cache contention is not).
bool gCpuTime = false;

double nowUs() {
    if (gCpuTime) {
        timespec ts{};
        clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
        return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) * 1e-3;
    }
    return std::chrono::duration<double, std::micro>(Clock::now().time_since_epoch()).count();
}

struct StageClock {
    static constexpr int kMaxStages = 16;
    const char* names[kMaxStages] = {};
    double us[kMaxStages] = {};
    int count = 0;
    double started = 0.0;
    const char* current = nullptr;
    // --diagnose: the twig mask right after the fruitless-twig rule (the pipeline thins it in place).
    const pickline::pipelines::LitchiBranchPipeline* pipeline = nullptr;
    std::vector<std::uint8_t>* keptMask = nullptr;

    void reset() {
        count = 0;
    }
};

void beginStage(void* context, const char* stage) {
    auto* c = static_cast<StageClock*>(context);
    c->current = stage;
    c->started = nowUs();
}

void endStage(void* context) {
    auto* c = static_cast<StageClock*>(context);
    const double us = nowUs() - c->started;
    if (c->keptMask != nullptr && std::string(c->current) == "fruitless_twigs") {
        const pickline::ConstLabelView m = c->pipeline->skeleton();
        c->keptMask->resize(m.pixelCount());
        for (int y = 0; y < m.height(); ++y) {
            std::copy(m.row(y), m.row(y) + m.width(),
                      c->keptMask->data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(m.width()));
        }
    }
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


// What --diagnose counts, summed over frames.
struct Diagnosis {
    static constexpr int kStages = 6;
    static constexpr const char* kStageNames[kStages] = {
        "twig cells in grid labels", "after thick-branch removal", "after fruitless-twig rule",
        "skeleton after pruning", "3D points", "line's cluster mostly its points"};
    long expected = 0;
    long reached[kStages] = {};
    long lines = 0;
    long linesOn[4] = {};  // fruit-bearing, main/fruitless branch, fruit, nothing
    std::vector<std::string> lostAt;
};

struct TruthObject {
    int id = 0;
    bool branch = false;
    bool fruitBearing = false;
    long visible = 0;
};

// Cell -> instance id: the instance of the first colour pixel of the cell labelled twig (as the
// grid labels give twig priority), else of the first pixel with any instance.
void cellInstances(const std::vector<std::uint16_t>& instances, const std::vector<std::uint8_t>& labels,
                   int colourW, int colourH, int scale, int gridW, int gridH, std::vector<int>& out) {
    out.assign(static_cast<std::size_t>(gridW * gridH), 0);
    for (int gy = 0; gy < gridH; ++gy) {
        for (int gx = 0; gx < gridW; ++gx) {
            int twig = 0, any = 0;
            for (int y = gy * scale; y < std::min(colourH, gy * scale + scale); ++y) {
                for (int x = gx * scale; x < std::min(colourW, gx * scale + scale); ++x) {
                    const auto i = static_cast<std::size_t>(y * colourW + x);
                    if (twig == 0 && labels[i] == pickline::kLabelTwig) twig = instances[i];
                    if (any == 0) any = instances[i];
                }
            }
            out[static_cast<std::size_t>(gy * gridW + gx)] = twig != 0 ? twig : any;
        }
    }
}

void diagnoseFrame(int frame, const std::vector<TruthObject>& truth, const std::vector<int>& cellId,
                   const pickline::pipelines::LitchiBranchPipeline& pipeline,
                   const std::vector<std::uint8_t>& keptMask, std::uint32_t clusters,
                   std::uint32_t minSupport, Diagnosis& d) {
    int maxId = 0;
    for (const auto& t : truth) maxId = std::max(maxId, t.id);
    std::vector<std::array<long, Diagnosis::kStages>> count(static_cast<std::size_t>(maxId + 1));
    for (auto& c : count) c.fill(0);
    const pickline::ConstLabelView grid = pipeline.gridLabels();
    const pickline::ConstLabelView filled = pipeline.filledLabels();
    const pickline::ConstLabelView skel = pipeline.skeleton();
    const int w = grid.width();
    auto idAt = [&](std::size_t cell) {
        const int id = cellId[cell];
        return id > 0 && id <= maxId ? id : 0;
    };
    for (int y = 0; y < grid.height(); ++y) {
        for (int x = 0; x < w; ++x) {
            const auto cell = static_cast<std::size_t>(y * w + x);
            const int id = idAt(cell);
            if (id == 0) continue;
            auto& c = count[static_cast<std::size_t>(id)];
            if (grid.at(x, y) == pickline::kLabelTwig) ++c[0];
            if (filled.at(x, y) == pickline::kLabelTwig) ++c[1];
            if (keptMask.size() > cell && keptMask[cell] != 0) ++c[2];
            if (skel.at(x, y) != 0) ++c[3];
        }
    }
    const pickline::PointCloud& cloud = pipeline.skeletonPoints();
    const auto labels = pipeline.clusterLabels();
    // Per cluster: the instance holding most of its points.
    std::vector<std::vector<long>> perCluster(clusters, std::vector<long>(static_cast<std::size_t>(maxId + 1), 0));
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        const int id = idAt(cloud.pixel()[i]);
        if (id > 0) ++count[static_cast<std::size_t>(id)][4];
        const std::int32_t l = labels[i];
        if (l >= 0 && static_cast<std::uint32_t>(l) < clusters) ++perCluster[static_cast<std::size_t>(l)][static_cast<std::size_t>(id)];
    }
    // A cluster with minSupport points gets a line.
    for (const auto& pc : perCluster) {
        long total = 0;
        for (long v : pc) total += v;
        if (total < static_cast<long>(minSupport)) continue;
        const auto best = static_cast<int>(std::max_element(pc.begin(), pc.end()) - pc.begin());
        ++d.lines;
        int kind = 3;
        for (const auto& t : truth) {
            if (t.id != best) continue;
            kind = t.branch ? (t.fruitBearing ? 0 : 1) : 2;
        }
        ++d.linesOn[kind];
        if (kind == 0) count[static_cast<std::size_t>(best)][5] = 1;
    }
    for (const auto& t : truth) {
        if (!t.branch || !t.fruitBearing || t.visible <= 0) continue;
        ++d.expected;
        const auto& c = count[static_cast<std::size_t>(t.id)];
        int s = 0;
        while (s < Diagnosis::kStages && c[static_cast<std::size_t>(s)] > 0) {
            ++d.reached[s];
            ++s;
        }
        if (s < Diagnosis::kStages) {
            char buf[160];
            std::snprintf(buf, sizeof buf, "frame %d branch %d (%ld px): lost at '%s' (counts %ld %ld %ld %ld %ld)",
                          frame, t.id, t.visible, Diagnosis::kStageNames[s], c[0], c[1], c[2], c[3], c[4]);
            d.lostAt.push_back(buf);
        }
    }
}

void printDiagnosis(const Diagnosis& d) {
    std::fprintf(stderr, "diagnosis: %ld visible fruit-bearing branches\n", d.expected);
    for (int s = 0; s < Diagnosis::kStages; ++s) {
        std::fprintf(stderr, "  %-34s %6ld (%.3f)\n", Diagnosis::kStageNames[s], d.reached[s],
                     d.expected > 0 ? static_cast<double>(d.reached[s]) / static_cast<double>(d.expected) : 0.0);
    }
    std::fprintf(stderr, "  lines %ld: on fruit-bearing %ld, other branch %ld, fruit %ld, nothing %ld\n",
                 d.lines, d.linesOn[0], d.linesOn[1], d.linesOn[2], d.linesOn[3]);
    for (const auto& l : d.lostAt) std::fprintf(stderr, "  %s\n", l.c_str());
}

std::vector<TruthObject> readTruth(const std::string& path) {
    std::vector<TruthObject> out;
    std::ifstream in(path);
    if (!in) return out;
    const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
    if (j.is_discarded() || !j.contains("objects")) return out;
    for (const auto& o : j["objects"]) {
        TruthObject t;
        t.id = o.value("id", 0);
        t.branch = o.value("kind", "") == "branch";
        t.fruitBearing = o.value("fruit_bearing", false);
        t.visible = o.value("visible_px", 0L);
        out.push_back(t);
    }
    return out;
}

int usage() {
    std::fprintf(stderr,
                 "usage: pickline-litchi-branch-replay --replay DIR --targets-out FILE "
                 "[--frames N] [--dump-dir DIR] [--repeat N] [--geometry grid|depth] [--scale N]\n"
                 "       [--point-radius N] [--no-thick] [--core-mm F] [--diagnose] [--nearest-points]\n"
                 "       [--spacing-mm F] [--outlier-mm F] [--min-path-mm F] [--max-k N] [--min-support N]\n"
                 "       [--fruit-radius N] [--min-contribution F] [--min-length-mm F]\n"
                 "       [--max-length-mm F] [--fruit-end-mm F] [--fruit-samples N]\n"
                 "       [--cpu-time] [--plain-kernels]\n");
    return 2;
}

}  // namespace

int main(int argc, char** argv) {
    std::string replay, targetsOut, dumpDir;
    int maxFrames = -1;
    int repeat = 1;
    bool diagnose = false;
    pickline::pipelines::LitchiBranchParams params;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (i + 1 >= argc && a != "--no-thick" && a != "--diagnose" && a != "--nearest-points" &&
            a != "--cpu-time" && a != "--plain-kernels") return usage();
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
        else if (a == "--no-thick") params.removeThickBranches = false;
        else if (a == "--diagnose") diagnose = true;
        else if (a == "--nearest-points") params.pointsAlongTwig = false;
        else if (a == "--cpu-time") gCpuTime = true;
        else if (a == "--plain-kernels") {
            params.grid.fastReduction = false;
            params.thickBranches.splitPasses = false;
        }
        else if (a == "--spacing-mm") params.skeletonPoints.spacing_mm = std::strtof(argv[++i], nullptr);
        else if (a == "--fruit-radius") params.skeletonPoints.fruitRadius = std::atoi(argv[++i]);
        else if (a == "--min-path-mm") params.skeletonPoints.minPathLength_mm = std::strtof(argv[++i], nullptr);
        else if (a == "--max-k") params.clustering.maxK = static_cast<std::uint32_t>(std::atoi(argv[++i]));
        else if (a == "--min-support") params.lines.minSupport = static_cast<std::uint32_t>(std::atoi(argv[++i]));
        else if (a == "--outlier-mm") params.skeletonPoints.outlier_mm = std::strtof(argv[++i], nullptr);
        else if (a == "--min-contribution") params.acceptance.minContribution = std::strtof(argv[++i], nullptr);
        else if (a == "--min-length-mm") params.acceptance.minLength_mm = std::strtof(argv[++i], nullptr);
        else if (a == "--max-length-mm") params.acceptance.maxLength_mm = std::strtof(argv[++i], nullptr);
        else if (a == "--fruit-samples") params.acceptance.minFruitSamples = std::atoi(argv[++i]);
        else if (a == "--fruit-end-mm") params.acceptance.fruitRadius_mm = std::strtof(argv[++i], nullptr);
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
    std::fprintf(stderr, "pipeline arena: %zu bytes (%.2f MiB) for colour %dx%d, depth %dx%d\n",
                 arena->used(), static_cast<double>(arena->used()) / (1024.0 * 1024.0), colourI.width,
                 colourI.height, depthI.width, depthI.height);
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
    Diagnosis diagnosis;
    std::vector<std::uint8_t> keptMask;
    std::vector<std::uint16_t> instances(labels.size());
    std::vector<int> cellId;
    if (diagnose) {
        clock.pipeline = &pipeline;
        clock.keptMask = &keptMask;
    }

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
        if (diagnose && !f.instances.empty()) {
            auto iv = pickline::Grey16View::packed(instances.data(), colourI.width, colourI.height);
            if (reader->readGrey16((replay + "/" + f.instances).c_str(), iv)) {
                // The first run's maps are gone after repeats; run once more for them.
                if (repeat > 1) (void)pipeline.process(dv, lv, lines, hooks);
                cellInstances(instances, labels, colourI.width, colourI.height, params.grid.scale,
                              pipeline.gridLabels().width(), pipeline.gridLabels().height(), cellId);
                diagnoseFrame(f.index, readTruth(replay + "/" + f.truth), cellId, pipeline, keptMask,
                              report->clustering.clusterCount, params.lines.minSupport, diagnosis);
            }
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
                     "(%s), lines %u, %.0f us; skeleton regions %u (no depth %u, short %u), seeds %u\n",
                     f.index, report->skeletonPixels, report->points.added, c.chosenK, c.eps_mm,
                     c.minPts, c.clusterCount, pickline::clustering::adaptiveStatusName(c.status),
                     fitted, total, report->skeletonPoints.regions, report->skeletonPoints.regionsNoDepth,
                     report->skeletonPoints.regionsShort, report->skeletonPoints.seeds);
        if (!dumpDir.empty()) {
            char name[64];
            std::snprintf(name, sizeof name, "/%06d", f.index);
            writeScaled(dumpDir + name + ".aligned.png", pipeline.alignedLabels(), 60);
            writeScaled(dumpDir + name + ".filled.png", pipeline.filledLabels(), 60);
            writeScaled(dumpDir + name + ".skeleton.png", pipeline.skeleton(), 255);
            if (diagnose && keptMask.size() == pipeline.skeleton().pixelCount()) {
                writeScaled(dumpDir + name + ".kept.png",
                            pickline::ConstLabelView::packed(keptMask.data(), pipeline.skeleton().width(),
                                                             pipeline.skeleton().height()),
                            255);
            }
        }
    }
    std::fprintf(stderr, "median per frame over %d frames (median of %d runs each):\n", done,
                 repeat);
    for (std::size_t s = 0; s < stageNames.size(); ++s) {
        std::fprintf(stderr, "  %-16s %9.1f us\n", stageNames[s], median(stageTimes[s]));
    }
    std::fprintf(stderr, "  %-16s %9.1f us\n", "total", median(totals));
    if (diagnose) printDiagnosis(diagnosis);
    return 0;
}
