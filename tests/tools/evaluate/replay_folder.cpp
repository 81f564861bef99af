#include "tests/tools/evaluate/replay_folder.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "algorithms/core/image_view.hpp"
#include "drivers/image_io/png.hpp"

namespace pickline::test {
namespace {

std::string framePath(int index, const char* suffix) {
    char name[64];
    std::snprintf(name, sizeof name, "frames/%06d.%s", index, suffix);
    return name;
}

std::string readAll(std::FILE* f) {
    std::string text;
    std::rewind(f);
    char buffer[4096];
    std::size_t n = 0;
    while ((n = std::fread(buffer, 1, sizeof buffer, f)) > 0) text.append(buffer, n);
    return text;
}

}  // namespace

ReplayFolder::ReplayFolder() {
    std::string pattern = (std::filesystem::temp_directory_path() / "pickline-eval-XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    dir_ = pattern;
    std::filesystem::create_directories(dir_ + "/frames");
    manifest.crop = "litchi";
    manifest.sensor = "kinect-v2";
    manifest.view = "canopy";
    manifest.generator = "evaluator test";
    Intrinsics colour;
    colour.width = 640;
    colour.height = 480;
    colour.fx = colour.fy = 500.0;
    colour.cx = 320.0;
    colour.cy = 240.0;
    calibration.colour.intrinsics = colour;
    Intrinsics depth = colour;
    depth.width = 320;
    depth.height = 240;
    depth.fx = depth.fy = 250.0;
    depth.cx = 160.0;
    depth.cy = 120.0;
    calibration.depth.intrinsics = depth;
}

ReplayFolder::~ReplayFolder() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
}

void ReplayFolder::addFrame(int index, const std::string& truthJson,
                            const std::vector<std::uint8_t>& labels, int width, int height) {
    ReplayFrameEntry e;
    e.index = index;
    e.t_us = static_cast<std::int64_t>(index) * 33333;
    e.colour = framePath(index, "colour.png");
    e.depth = framePath(index, "depth.png");
    if (!truthJson.empty()) {
        e.truth = framePath(index, "truth.json");
        writeText(e.truth, truthJson);
    }
    if (!labels.empty()) {
        e.labels = framePath(index, "labels.png");
        const auto view = ConstLabelView::packed(labels.data(), width, height);
        if (!writePngGrey8(path(e.labels).c_str(), view)) throw std::runtime_error("labels png");
    }
    manifest.frames.push_back(e);
}

void ReplayFolder::writeText(const std::string& relative, const std::string& text) const {
    const std::filesystem::path p = path(relative);
    std::filesystem::create_directories(p.parent_path());
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    out << text;
}

void ReplayFolder::finish() {
    if (!writeManifest(dir_, manifest)) throw std::runtime_error("writeManifest failed");
    if (!writeCalibration(path(manifest.calibration), calibration)) {
        throw std::runtime_error("writeCalibration failed");
    }
}

CliResult runCli(int (*entry)(int, const char* const*, std::FILE*, std::FILE*),
                 const std::vector<std::string>& args) {
    std::vector<const char*> argv;
    argv.push_back("tool");
    for (const std::string& a : args) argv.push_back(a.c_str());
    std::FILE* out = std::tmpfile();
    std::FILE* err = std::tmpfile();
    CliResult r;
    r.status = entry(static_cast<int>(argv.size()), argv.data(), out, err);
    std::fflush(out);
    std::fflush(err);
    r.out = readAll(out);
    r.err = readAll(err);
    std::fclose(out);
    std::fclose(err);
    return r;
}

}  // namespace pickline::test
