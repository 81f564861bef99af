// The depth sensor's faults, applied to the exact depth the depth camera's rays found: noise that
// grows with z^2, no return from sky or out of range, none at grazing angles, thin twigs that lose
// their depth, flying pixels behind depth edges. Every decision is kept in a per-pixel fault mask,
// so a test can tell a pixel dropped by design from one wrongly missing.
#pragma once

#include <cstdint>
#include <vector>

#include "algorithms/core/camera_model.hpp"
#include "algorithms/core/random.hpp"
#include "tools/scenegen/ray_caster.hpp"
#include "tools/scenegen/scene.hpp"
#include "tools/scenegen/scene_params.hpp"

namespace pickline::scenegen {

enum DepthFault : std::uint8_t {
    kDepthValid = 0,       // measured: true z plus noise within the noise bound
    kDepthNoReturn = 1,    // open sky: nothing to measure
    kDepthOutOfRange = 2,  // nearer or farther than the sensor measures
    kDepthGrazing = 3,     // surface seen nearly edge-on
    kDepthThinTwig = 4,    // twig thinner than the sensor resolves, dropped
    kDepthFlying = 5,      // behind a depth edge: a mix of the two depths
};

// Largest noise the model adds at depth z (mm): the Irwin-Hall draw ends at 6 sigma, plus the
// rounding to whole millimetres.
double depthNoiseBound_mm(const FaultParams& fault, Light light, double z_mm) noexcept;
double depthNoiseSigma_mm(const FaultParams& fault, Light light, double z_mm) noexcept;

// Turns the exact surface `truth` (depth camera rays; background already filled in, sky as kNoHit)
// into the sensor's uint16 depth and its fault mask. With `faultsOn` false only the physical limits
// remain (sky and range): no noise, no drops, no flying pixels.
void applyDepthFaults(const SurfaceBuffer& truth, const Scene& scene, const CameraModel& camera,
                      const SceneParams& params, bool faultsOn, Random& random,
                      std::vector<std::uint16_t>& depth_mm, std::vector<std::uint8_t>& fault);

}  // namespace pickline::scenegen
