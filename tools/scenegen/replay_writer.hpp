// Writes a generated sequence as a replay folder (REPLAY-FORMAT.md): manifest.json and
// calibration.json through pickline::replay, and per frame the colour, depth, labels and instances
// PNGs and truth.json. Same parameters and seed, same bytes.
#pragma once

#include <cstdint>
#include <string>

#include "algorithms/core/error.hpp"
#include "tools/scenegen/frame_renderer.hpp"
#include "tools/scenegen/scene_params.hpp"
#include "tools/scenegen/sensor_rig.hpp"

namespace pickline::scenegen {

// Progress callback: called after each frame with its index and render time (microseconds).
using FrameDoneFn = void (*)(void* context, int frameIndex, std::int64_t render_us);

// Renders `frames` frames into `outDir` (created if missing; existing frame files are replaced).
Status writeReplay(const SceneParams& params, std::uint64_t seed, int frames, const std::string& outDir,
                   FrameDoneFn onFrame = nullptr, void* context = nullptr);

// One rendered frame's five files under `outDir`/frames/.
Status writeFrameFiles(const RenderedFrame& frame, const SensorRig& rig, const std::string& outDir, int index);

}  // namespace pickline::scenegen
