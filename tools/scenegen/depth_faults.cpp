#include "tools/scenegen/depth_faults.hpp"

#include <algorithm>
#include <cmath>

namespace pickline::scenegen {

double depthNoiseSigma_mm(const FaultParams& fault, Light light, double z_mm) noexcept {
    const double z_m = z_mm * 0.001;
    const double sigma = fault.noiseBase_mm + fault.noisePerM2_mm * z_m * z_m;
    return light == Light::kSunny ? sigma * fault.sunNoiseFactor : sigma;
}

double depthNoiseBound_mm(const FaultParams& fault, Light light, double z_mm) noexcept {
    return 6.0 * depthNoiseSigma_mm(fault, light, z_mm) + 0.5;
}

namespace {

// The nearest depth among the 4-neighbours, when it is a jump of more than `jump` in front.
bool nearerNeighbour(const SurfaceBuffer& s, int u, int v, double jump, double& nearer) {
    const double z = s.z_mm[s.index(u, v)];
    nearer = z;
    const int du[4] = {-1, 1, 0, 0};
    const int dv[4] = {0, 0, -1, 1};
    for (int k = 0; k < 4; ++k) {
        const int x = u + du[k];
        const int y = v + dv[k];
        if (x < 0 || y < 0 || x >= s.width || y >= s.height) continue;
        nearer = std::min(nearer, s.z_mm[s.index(x, y)]);
    }
    return nearer < z - jump;
}

std::uint8_t decide(const SurfaceBuffer& s, const Scene& scene, const CameraModel& camera,
                    const SceneParams& p, bool faultsOn, Random& random, int u, int v, double& z) {
    const std::size_t i = s.index(u, v);
    z = s.z_mm[i];
    if (z >= SurfaceBuffer::kNoHit) return kDepthNoReturn;
    if (z < p.fault.minRange_mm || z > p.fault.maxRange_mm) return kDepthOutOfRange;
    if (!faultsOn) return kDepthValid;
    const int material = s.material[i];
    if (material >= 0) {
        const Vec3 ray = pixelRay(camera, u, v);
        if (std::fabs(dot(ray, s.normal[i])) < p.fault.grazingCos) return kDepthGrazing;
        const bool twig = scene.materials[static_cast<std::size_t>(material)].label == 2;
        const double diameter_px = 2.0 * s.aux_mm[i] * camera.intrinsics.fx / z;
        if (twig && diameter_px < p.fault.thinTwigPx && random.uniform() < p.fault.thinTwigDropProbability) {
            return kDepthThinTwig;
        }
    }
    double nearer = z;
    if (nearerNeighbour(s, u, v, p.fault.flyingJump_mm, nearer) && random.uniform() < p.fault.flyingProbability) {
        z = nearer + (z - nearer) * random.uniform(0.15, 0.85);
        return kDepthFlying;
    }
    return kDepthValid;
}

}  // namespace

void applyDepthFaults(const SurfaceBuffer& truth, const Scene& scene, const CameraModel& camera,
                      const SceneParams& params, bool faultsOn, Random& random,
                      std::vector<std::uint16_t>& depth_mm, std::vector<std::uint8_t>& fault) {
    const auto n = static_cast<std::size_t>(truth.width) * static_cast<std::size_t>(truth.height);
    depth_mm.assign(n, 0);
    fault.assign(n, kDepthValid);
    for (int v = 0; v < truth.height; ++v) {
        for (int u = 0; u < truth.width; ++u) {
            const std::size_t i = truth.index(u, v);
            double z = 0.0;
            const std::uint8_t f = decide(truth, scene, camera, params, faultsOn, random, u, v, z);
            fault[i] = f;
            if (f != kDepthValid && f != kDepthFlying) continue;
            if (faultsOn) z += random.normalish() * depthNoiseSigma_mm(params.fault, params.light, z);
            depth_mm[i] = static_cast<std::uint16_t>(std::clamp(std::floor(z + 0.5), 1.0, 65535.0));
        }
    }
}

}  // namespace pickline::scenegen
