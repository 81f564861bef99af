#include "tools/scenegen/replay_writer.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <system_error>

#include "drivers/image_io/png.hpp"
#include "drivers/replay/replay_format.hpp"
#include "tools/scenegen/ground_truth.hpp"

namespace pickline::scenegen {

namespace {

std::string frameName(int index, const char* suffix) {
    char name[64];
    std::snprintf(name, sizeof name, "frames/%06d.%s", index, suffix);
    return name;
}

Status writeText(const std::string& path, const std::string& text) {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (f == nullptr) return std::unexpected(Error::fromErrno(ErrorCode::kIo, errno, "cannot create %s", path.c_str()));
    const std::size_t wrote = std::fwrite(text.data(), 1, text.size(), f);
    const int closed = std::fclose(f);
    if (wrote != text.size() || closed != 0) {
        return std::unexpected(Error::fromErrno(ErrorCode::kIo, errno, "%s: write failed", path.c_str()));
    }
    return {};
}

RigidTransform toRigid(const Pose& pose) {
    RigidTransform t;
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) t.rotation(r, c) = pose.rotation.m[r * 3 + c];
    }
    t.translation_mm = {pose.translation_mm.x, pose.translation_mm.y, pose.translation_mm.z};
    return t;
}

ReplayFrameEntry frameEntry(int index, std::int64_t interval_us) {
    ReplayFrameEntry e;
    e.index = index;
    e.t_us = static_cast<std::int64_t>(index) * interval_us;
    e.colour = frameName(index, "colour.png");
    e.depth = frameName(index, "depth.png");
    e.labels = frameName(index, "labels.png");
    e.instances = frameName(index, "instances.png");
    e.truth = frameName(index, "truth.json");
    return e;
}

}  // namespace

Status writeFrameFiles(const RenderedFrame& f, const SensorRig& rig, const std::string& outDir, int index) {
    const int cw = rig.colour.intrinsics.width;
    const int ch = rig.colour.intrinsics.height;
    const int dw = rig.depth.intrinsics.width;
    const int dh = rig.depth.intrinsics.height;
    const std::string base = outDir + "/";
    PICKLINE_TRY(writePngRgb8((base + frameName(index, "colour.png")).c_str(),
                              ConstColourView::packed(f.colour.data(), cw, ch)));
    PICKLINE_TRY(writePngGrey16((base + frameName(index, "depth.png")).c_str(),
                                ConstGrey16View::packed(f.depth_mm.data(), dw, dh)));
    PICKLINE_TRY(writePngGrey8((base + frameName(index, "labels.png")).c_str(),
                               ConstLabelView::packed(f.labels.data(), cw, ch)));
    PICKLINE_TRY(writePngGrey16((base + frameName(index, "instances.png")).c_str(),
                                ConstGrey16View::packed(f.instances.data(), cw, ch)));
    return writeText(base + frameName(index, "truth.json"), truthJson(f.truth));
}

Status writeReplay(const SceneParams& params, std::uint64_t seed, int frames, const std::string& outDir,
                   FrameDoneFn onFrame, void* context) {
    if (frames < 1 || frames > 100000) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange, "frames %d must be 1..100000", frames);
    }
    std::error_code ec;
    std::filesystem::create_directories(outDir + "/frames", ec);
    if (ec) {
        return PICKLINE_FAIL(ErrorCode::kIo, "cannot create %s/frames: %s", outDir.c_str(), ec.message().c_str());
    }
    const SensorRig rig = makeSensorRig(params, seed);
    ReplayManifest manifest;
    manifest.crop = cropName(params.crop);
    manifest.sensor = sensorName(params.sensor);
    manifest.view = viewName(params.view);
    char generator[160];
    std::snprintf(generator, sizeof generator, "pickline-scenegen seed %llu light %s faults %s",
                  static_cast<unsigned long long>(seed), lightName(params.light), params.faults ? "on" : "off");
    manifest.generator = generator;
    for (int i = 0; i < frames; ++i) {
        const auto start = std::chrono::steady_clock::now();
        const RenderedFrame f = renderFrame(params, rig, seed, i);
        const auto took = std::chrono::steady_clock::now() - start;
        PICKLINE_TRY(writeFrameFiles(f, rig, outDir, i));
        manifest.frames.push_back(frameEntry(i, params.frameInterval_us));
        if (onFrame != nullptr) {
            onFrame(context, i, std::chrono::duration_cast<std::chrono::microseconds>(took).count());
        }
    }
    // calibration.json holds the nominal extrinsics; the frames were rendered with the true ones.
    Calibration calibration;
    calibration.colour = rig.colour;
    calibration.depth = rig.depth;
    calibration.colourFromDepth = toRigid(rig.nominalColourFromDepth);
    PICKLINE_TRY(writeCalibration(outDir + "/" + manifest.calibration, calibration));
    return writeManifest(outDir, manifest);
}

}  // namespace pickline::scenegen
