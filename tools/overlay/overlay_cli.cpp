#include "tools/overlay/overlay_cli.hpp"

#include <cerrno>
#include <cstdlib>
#include <string>

#include "drivers/image_io/png.hpp"
#include "tools/evaluate/dataset.hpp"
#include "tools/evaluate/png_images.hpp"
#include "tools/overlay/overlay_drawing.hpp"

namespace pickline {
namespace {

constexpr const char* kHelp = R"(usage: pickline-overlay --truth DIR --frame N --out FILE.png [options]

Draws frame N's ground truth (yellow) and the firmware's targets (red) over its colour image:
picking lines with endpoints (picking point: + truth, x predicted), fruits as circles of their
projected radius with pose arrows, bunch boxes, stem bifurcations (diamonds), and a legend.
Hidden truth (visible_px 0) is drawn thin; fruitless branches are not drawn.

  --truth DIR       replay folder (manifest.json, calibration.json, frames/)
  --frame N         the frame's index in the manifest
  --out FILE.png    the picture to write
  --targets FILE    the firmware's --targets-out file (without it: truth only)
  --no-truth        draw the targets only
  --thickness PX    line thickness, default 2
  --help            this text
)";

struct Arguments {
    std::string truth;
    std::string targets;
    std::string out;
    long long frame = -1;
    bool drawTruth = true;
    int thickness = 2;
    bool help = false;
};

bool parseInteger(const char* text, long long lo, long long hi, long long& out) {
    errno = 0;
    char* end = nullptr;
    const long long v = std::strtoll(text, &end, 10);
    if (errno != 0 || end == text || *end != '\0' || v < lo || v > hi) return false;
    out = v;
    return true;
}

std::string parseArguments(int argc, const char* const* argv, Arguments& a) {
    for (int i = 1; i < argc; ++i) {
        const std::string flag = argv[i];
        if (flag == "--help" || flag == "-h") {
            a.help = true;
            continue;
        }
        if (flag == "--no-truth") {
            a.drawTruth = false;
            continue;
        }
        if (i + 1 >= argc) return flag + " needs a value (or is unknown)";
        const char* value = argv[++i];
        long long n = 0;
        if (flag == "--truth") {
            a.truth = value;
        } else if (flag == "--targets") {
            a.targets = value;
        } else if (flag == "--out") {
            a.out = value;
        } else if (flag == "--frame") {
            if (!parseInteger(value, 0, INT32_MAX, n)) return "--frame: '" + std::string(value) + "' is not a frame index";
            a.frame = n;
        } else if (flag == "--thickness") {
            if (!parseInteger(value, 1, 20, n)) return "--thickness: '" + std::string(value) + "' is not 1..20";
            a.thickness = static_cast<int>(n);
        } else {
            return "unknown option " + flag;
        }
    }
    if (a.help) return {};
    if (a.truth.empty()) return "--truth DIR is required";
    if (a.frame < 0) return "--frame N is required";
    if (a.out.empty()) return "--out FILE.png is required";
    return {};
}

Status render(const Arguments& a) {
    auto data = loadDataset(a.truth);
    if (!data) return std::unexpected(data.error());
    const DatasetFrame* frame = data->find(a.frame);
    if (frame == nullptr) {
        return PICKLINE_FAIL(ErrorCode::kNotFound, "%s/manifest.json: no frame %lld",
                             a.truth.c_str(), a.frame);
    }
    auto calibration = readCalibration(data->path(data->manifest.calibration));
    if (!calibration) return std::unexpected(calibration.error());
    std::vector<TargetsFrame> targets;
    if (!a.targets.empty()) {
        auto read = readTargetsFile(a.targets);
        if (!read) return std::unexpected(read.error());
        targets = std::move(*read);
    }
    const TargetsFrame* predicted = nullptr;
    for (const TargetsFrame& t : targets) {
        if (t.frame == a.frame) predicted = &t;
    }
    auto image = readColourPng(data->path(frame->colour));
    if (!image) return std::unexpected(image.error());
    OverlayStyle style;
    style.thickness_px = a.thickness;
    style.frame = a.frame;
    const TruthFrame* truth = a.drawTruth && frame->truth ? &*frame->truth : nullptr;
    PICKLINE_TRY(drawOverlay(image->view(), *calibration, truth, predicted, style));
    return writePngRgb8(a.out.c_str(), image->view());
}

}  // namespace

int runOverlay(int argc, const char* const* argv, std::FILE* out, std::FILE* err) {
    Arguments args;
    const std::string usage = parseArguments(argc, argv, args);
    if (!usage.empty()) {
        std::fprintf(err, "pickline-overlay: %s (see --help)\n", usage.c_str());
        return 2;
    }
    if (args.help) {
        std::fputs(kHelp, out);
        return 0;
    }
    const Status done = render(args);
    if (!done) {
        std::fprintf(err, "pickline-overlay: %s\n", done.error().message());
        return 1;
    }
    std::fprintf(out, "%s\n", args.out.c_str());
    return 0;
}

}  // namespace pickline
