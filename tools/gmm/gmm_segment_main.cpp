// pickline-gmm-segment --model FILE --replay DIR --out DIR [--threshold P] [--lut-bits B]
//
// Segments every colour frame of a replay folder with the GMM-Bayes segmenter exactly as the
// firmware does (algorithms/segmentation/gmm), writes OUT/frames/NNNNNN.labels.png (the truth's
// paths, so `pickline-evaluate --truth DIR --pred-labels OUT` scores them) and prints the time of
// segment() per frame (median and mean wall time, and the thread's CPU time). Tool code: may allocate.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "algorithms/segmentation/gmm/gmm_segmenter.hpp"
#include "drivers/image_io/png.hpp"
#include "drivers/replay/replay_format.hpp"

namespace {

int usage() {
    std::fprintf(stderr,
                 "usage: pickline-gmm-segment --model FILE --replay DIR --out DIR [--threshold P] "
                 "[--lut-bits B]\n");
    return 2;
}

}  // namespace

int main(int argc, char** argv) {
    using namespace pickline;
    std::string modelPath, replayDir, outDir;
    segmentation::GmmSegmenterParams params;
    for (int i = 1; i + 1 < argc; i += 2) {
        const std::string flag = argv[i];
        if (flag == "--model") modelPath = argv[i + 1];
        else if (flag == "--replay") replayDir = argv[i + 1];
        else if (flag == "--out") outDir = argv[i + 1];
        else if (flag == "--threshold") params.posteriorThreshold = std::atof(argv[i + 1]);
        else if (flag == "--lut-bits") params.lutBits = std::atoi(argv[i + 1]);
        else return usage();
    }
    if (modelPath.empty() || replayDir.empty() || outDir.empty() || argc % 2 == 0) return usage();
    std::ifstream in(modelPath, std::ios::binary);
    const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    auto model = segmentation::parseGmmModel(text, modelPath.c_str());
    if (!model) {
        std::fprintf(stderr, "%s\n", model.error().message());
        return 1;
    }
    auto seg = segmentation::GmmSegmenter::create(*model, params);
    auto manifest = readManifest(replayDir);
    if (!seg || !manifest) {
        std::fprintf(stderr, "%s\n", !seg ? seg.error().message() : manifest.error().message());
        return 1;
    }
    auto calibration = readCalibration(replayDir + "/" + manifest->calibration);
    if (!calibration) {
        std::fprintf(stderr, "%s\n", calibration.error().message());
        return 1;
    }
    const int w = calibration->colour.intrinsics.width;
    const int h = calibration->colour.intrinsics.height;
    auto arena = Arena::create((std::size_t{1} << (3 * params.lutBits)) + (std::size_t{64} << 20));
    if (!arena) return 1;
    if (auto c = seg->configure(w, h, *arena); !c) {
        std::fprintf(stderr, "%s\n", c.error().message());
        return 1;
    }
    auto reader = PngReader::create(*arena, std::size_t{16} << 20, PngReader::scratchBytesFor(w));
    if (!reader) {
        std::fprintf(stderr, "%s\n", reader.error().message());
        return 1;
    }
    std::vector<Rgb8> colour(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
    std::vector<std::uint8_t> labels(colour.size());
    const ColourView cv = ColourView::packed(colour.data(), w, h);
    const LabelView lv = LabelView::packed(labels.data(), w, h);
    std::vector<double> times_us;
    std::vector<double> cpu_us;  // this thread's CPU clock: one core's work, whatever the machine's load
    std::filesystem::create_directories(outDir + "/frames");
    for (const ReplayFrameEntry& f : manifest->frames) {
        const std::string path = replayDir + "/" + f.colour;
        if (auto r = reader->readRgb8(path.c_str(), cv); !r) {
            std::fprintf(stderr, "%s\n", r.error().message());
            return 1;
        }
        timespec c0{}, c1{};
        clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c0);
        const auto t0 = std::chrono::steady_clock::now();
        const Status s = seg->segment(cv, lv);
        const auto t1 = std::chrono::steady_clock::now();
        clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c1);
        cpu_us.push_back(static_cast<double>(c1.tv_sec - c0.tv_sec) * 1e6 +
                         static_cast<double>(c1.tv_nsec - c0.tv_nsec) / 1e3);
        if (!s) {
            std::fprintf(stderr, "%s\n", s.error().message());
            return 1;
        }
        times_us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
        char name[64];
        std::snprintf(name, sizeof name, "/frames/%06d.labels.png", f.index);
        if (auto wr = writePngGrey8((outDir + name).c_str(), lv); !wr) {
            std::fprintf(stderr, "%s\n", wr.error().message());
            return 1;
        }
    }
    if (times_us.empty()) return 0;
    std::vector<double> sorted = times_us;
    std::sort(sorted.begin(), sorted.end());
    double sum = 0.0;
    for (double t : times_us) sum += t;
    std::printf("%s: %zu frames %dx%d, segment() median %.0f us, mean %.0f us, max %.0f us (%s)\n",
                replayDir.c_str(), times_us.size(), w, h, sorted[sorted.size() / 2],
                sum / static_cast<double>(times_us.size()), sorted.back(), seg->description());
    std::sort(cpu_us.begin(), cpu_us.end());
    std::printf("segment() CPU time: median %.0f us, max %.0f us\n", cpu_us[cpu_us.size() / 2], cpu_us.back());
    return 0;
}
