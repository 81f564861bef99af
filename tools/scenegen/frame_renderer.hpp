// One frame of a sequence, rendered: the scene drawn from the seed and frame index, the colour
// camera's colour, labels and instances, the depth camera's faulted depth with its fault mask and
// exact surface, and the frame's ground truth. Tool code: allocates freely.
#pragma once

#include <cstdint>
#include <vector>

#include "algorithms/core/image_view.hpp"
#include "tools/scenegen/depth_faults.hpp"
#include "tools/scenegen/ground_truth.hpp"
#include "tools/scenegen/ray_caster.hpp"
#include "tools/scenegen/scene.hpp"
#include "tools/scenegen/scene_params.hpp"
#include "tools/scenegen/sensor_rig.hpp"

namespace pickline::scenegen {

struct RenderedFrame {
    Scene scene;
    // Colour camera resolution.
    std::vector<Rgb8> colour;
    std::vector<std::uint8_t> labels;      // labels.png classes
    std::vector<std::uint16_t> instances;  // object id, 0 = none (close view: bunch and fork ids)
    std::vector<std::uint16_t> surfaceObjects;  // the object each pixel shows (= instances but in the
                                                // close view, whose labels are drawn over it)
    std::vector<float> colourZ_mm;         // z of the surface each colour pixel shows (sky: 1e30)
    // Depth camera resolution.
    std::vector<std::uint16_t> depth_mm;   // what the sensor reports, 0 = none
    std::vector<std::uint8_t> depthFault;  // DepthFault per pixel: why a pixel is 0 or flying
    SurfaceBuffer depthSurface;            // exact surface each depth ray hit (background filled in)
    FrameTruth truth;
};

// Seeds of the independent random streams of a frame, from the sequence seed and the frame index.
std::uint64_t frameSeed(std::uint64_t seed, int frameIndex, std::uint64_t stream) noexcept;

// Renders frame `frameIndex` of the sequence `seed` with `rig` (use makeSensorRig). `params` must
// have passed validateSceneParams.
RenderedFrame renderFrame(const SceneParams& params, const SensorRig& rig, std::uint64_t seed, int frameIndex);

}  // namespace pickline::scenegen
