// pickline-citrus-features --replay DIR [--replay DIR ...] --out FILE [--gmm MODEL] [--svm MODEL]
//                          [--no-svm] [--stride N] [--min-cluster-points N] [--dc-quantile Q]
//                          [--dc-max MM] [--rho-min R] [--delta-min MM] [--duplicate-share S]
//                          [--duplicate-residual MM] [--svm-threshold T]
//
// Runs the citrus fruit pipeline (algorithms/pipelines/citrus_fruit) over every frame of the
// replay folders, on the truth label maps or, with --gmm, on the GMM-Bayes segmenter's, and writes
// one line per cluster of at least min_cluster_points points:
//   <folder> <frame> <centre x y z mm> <points> <decision> <reported> <fruit x y z mm> <radius mm>
//   <366 features>
// (centre: the cluster's mean; decision: the SVM's value, 0 without one; reported: 1 when the
// pipeline reports it as a fruit (accepted, not a duplicate); fruit and radius: the
// localisation the pipeline reports for it, also for rejected clusters). Parameters: the
// pipeline's defaults (those of the [citrus_fruit] keys), each flag overriding one of them as the
// key of the same name does; the GMM's posterior threshold is the paper's 0.2. --no-svm drops a
// --svm given before it (for the clusters a new SVM is trained on).
// tools/citrus/train_svm.py labels the clusters against each frame's truth.json and trains the SVM
// on them. Tool code: may allocate.
#include <algorithm>
#include <cstdio>
#include <ctime>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>
#include <vector>

#include "algorithms/pipelines/citrus_fruit/citrus_fruit_pipeline.hpp"
#include "algorithms/segmentation/gmm/gmm_segmenter.hpp"
#include "drivers/image_io/png.hpp"
#include "drivers/replay/replay_format.hpp"

namespace {

using namespace pickline;

int usage() {
    std::fprintf(stderr,
                 "usage: pickline-citrus-features --replay DIR [--replay DIR ...] --out FILE [--gmm MODEL] "
                 "[--svm MODEL] [--no-svm] [--stride N] [--min-cluster-points N] [--dc-quantile Q] [--dc-max MM] "
                 "[--rho-min R] [--delta-min MM] "
                 "[--duplicate-share S] [--duplicate-residual MM] [--svm-threshold T]\n");
    return 2;
}

std::optional<std::string> readText(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return std::nullopt;
    return std::string{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

int fail(const Error& e) {
    std::fprintf(stderr, "pickline-citrus-features: %s\n", e.message());
    return 1;
}

}  // namespace

int main(int argc, char** argv) {
    std::vector<std::string> folders;
    std::string outPath, gmmPath, svmPath;
    pipelines::CitrusFruitParams params;
    params.clustering.maxPoints = 30000;  // [citrus_fruit] max_candidates
    const double posteriorThreshold = 0.2;  // citrus paper Sec. 2.2.2, as board/host-replay/citrus.toml
    bool noSvm = false;
    for (int i = 1; i < argc; ++i) {
        const std::string flag = argv[i];
        if (flag == "--no-svm") {
            noSvm = true;
            continue;
        }
        if (i + 1 >= argc) return usage();
        const char* value = argv[++i];
        if (flag == "--replay") folders.emplace_back(value);
        else if (flag == "--out") outPath = value;
        else if (flag == "--gmm") gmmPath = value;
        else if (flag == "--svm") svmPath = value;
        else if (flag == "--stride") params.pixelStride = std::atoi(value);
        else if (flag == "--min-cluster-points") params.minClusterPoints = static_cast<std::uint32_t>(std::atoi(value));
        else if (flag == "--dc-quantile") params.clustering.dcQuantile = std::atof(value);
        else if (flag == "--dc-max") params.clustering.dcMax_mm = std::atof(value);
        else if (flag == "--rho-min") params.clustering.rhoMin = std::atof(value);
        else if (flag == "--delta-min") params.clustering.deltaMin_mm = std::atof(value);
        else if (flag == "--duplicate-residual") params.duplicateResidual_mm = std::atof(value);
        else if (flag == "--duplicate-share") params.duplicateShare = std::atof(value);
        else if (flag == "--svm-threshold") params.svmThreshold = std::atof(value);
        else return usage();
    }
    if (noSvm) svmPath.clear();
    if (folders.empty() || outPath.empty()) return usage();
    std::optional<segmentation::GmmSegmenter> gmm;
    if (!gmmPath.empty()) {
        auto text = readText(gmmPath);
        if (!text) return std::fprintf(stderr, "cannot read %s\n", gmmPath.c_str()), 1;
        auto model = segmentation::parseGmmModel(*text, gmmPath.c_str());
        if (!model) return fail(model.error());
        auto seg = segmentation::GmmSegmenter::create(*model, {.posteriorThreshold = posteriorThreshold});
        if (!seg) return fail(seg.error());
        gmm.emplace(std::move(*seg));
    }
    std::optional<pipelines::RbfSvm> svm;
    if (!svmPath.empty()) {
        auto text = readText(svmPath);
        if (!text) return std::fprintf(stderr, "cannot read %s\n", svmPath.c_str()), 1;
        auto parsed = pipelines::RbfSvm::parse(*text, pipelines::kCitrusFeatureSize, svmPath.c_str());
        if (!parsed) return fail(parsed.error());
        svm.emplace(std::move(*parsed));
    }
    std::FILE* out = std::fopen(outPath.c_str(), "w");
    if (out == nullptr) return std::fprintf(stderr, "cannot write %s\n", outPath.c_str()), 1;
    std::size_t clusters = 0, frames = 0;
    std::vector<double> cpu_us;  // process() on this thread's CPU clock: one core's work, whatever the load
    for (const std::string& dir : folders) {
        auto manifest = readManifest(dir);
        if (!manifest) return fail(manifest.error());
        auto calibration = readCalibration(dir + "/" + manifest->calibration);
        if (!calibration) return fail(calibration.error());
        const int cw = calibration->colour.intrinsics.width, ch = calibration->colour.intrinsics.height;
        const int dw = calibration->depth.intrinsics.width, dh = calibration->depth.intrinsics.height;
        auto arena = Arena::create(std::size_t{256} << 20);
        if (!arena) return fail(arena.error());
        params.svm = svm ? &*svm : nullptr;
        pipelines::CitrusFruitPipeline pipeline;
        if (auto c = pipeline.configure(params, calibration->depth, calibration->colour,
                                        calibration->colourFromDepth, *arena); !c) {
            return fail(c.error());
        }
        if (gmm) {
            if (auto c = gmm->configure(cw, ch, *arena); !c) return fail(c.error());
        }
        auto reader = PngReader::create(*arena, std::size_t{32} << 20, PngReader::scratchBytesFor(std::max(cw, dw)));
        if (!reader) return fail(reader.error());
        std::vector<Rgb8> colour(static_cast<std::size_t>(cw) * static_cast<std::size_t>(ch));
        std::vector<std::uint8_t> labels(colour.size());
        std::vector<std::uint16_t> depth(static_cast<std::size_t>(dw) * static_cast<std::size_t>(dh));
        std::vector<FruitPose> fruits(256);
        const ColourView cv = ColourView::packed(colour.data(), cw, ch);
        const LabelView lv = LabelView::packed(labels.data(), cw, ch);
        const Grey16View dv = Grey16View::packed(depth.data(), dw, dh);
        for (const ReplayFrameEntry& f : manifest->frames) {
            if (auto r = reader->readRgb8((dir + "/" + f.colour).c_str(), cv); !r) return fail(r.error());
            if (auto r = reader->readGrey16((dir + "/" + f.depth).c_str(), dv); !r) return fail(r.error());
            if (gmm) {
                if (auto r = gmm->segment(cv, lv); !r) return fail(r.error());
            } else {
                if (f.labels.empty()) return std::fprintf(stderr, "%s: frame %d has no labels\n", dir.c_str(), f.index), 1;
                if (auto r = reader->readGrey8((dir + "/" + f.labels).c_str(), lv); !r) return fail(r.error());
            }
            timespec t0{}, t1{};
            clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t0);
            auto report = pipeline.process(ConstDepthView::packed(depth.data(), dw, dh),
                                           ConstColourView::packed(colour.data(), cw, ch),
                                           ConstLabelView::packed(labels.data(), cw, ch), fruits);
            clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t1);
            if (!report) return fail(report.error());
            cpu_us.push_back(static_cast<double>(t1.tv_sec - t0.tv_sec) * 1e6 +
                             static_cast<double>(t1.tv_nsec - t0.tv_nsec) / 1e3);
            ++frames;
            const auto list = pipeline.clusters();
            for (std::size_t c = 0; c < list.size(); ++c) {
                const pipelines::CitrusCluster& k = list[c];
                std::fprintf(out, "%s %d %.3f %.3f %.3f %u %.9g %d %.3f %.3f %.3f %.3f", dir.c_str(), f.index,
                             static_cast<double>(k.centre_mm[0]), static_cast<double>(k.centre_mm[1]),
                             static_cast<double>(k.centre_mm[2]), k.points, k.decision, k.accepted && !k.duplicate ? 1 : 0,
                             static_cast<double>(k.fruit.centre_mm.x()), static_cast<double>(k.fruit.centre_mm.y()),
                             static_cast<double>(k.fruit.centre_mm.z()), static_cast<double>(k.fruit.radius_mm));
                for (const float v : pipeline.features(c)) std::fprintf(out, " %.9g", static_cast<double>(v));
                std::fputc('\n', out);
                ++clusters;
            }
        }
    }
    std::fclose(out);
    std::printf("%zu clusters from %zu frames written to %s\n", clusters, frames, outPath.c_str());
    if (!cpu_us.empty()) {
        std::sort(cpu_us.begin(), cpu_us.end());
        std::printf("pipeline process() CPU time per frame (labels given): median %.1f ms, p90 %.1f ms, max %.1f ms\n",
                    cpu_us[cpu_us.size() / 2] / 1e3, cpu_us[cpu_us.size() * 9 / 10] / 1e3, cpu_us.back() / 1e3);
    }
    return 0;
}
