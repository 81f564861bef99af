#include "tools/scenegen/frame_renderer.hpp"

#include <algorithm>
#include <cmath>

#include "algorithms/core/random.hpp"
#include "tools/scenegen/background.hpp"
#include "tools/scenegen/close_labels.hpp"
#include "tools/scenegen/lighting.hpp"
#include "tools/scenegen/scene_builder.hpp"

namespace pickline::scenegen {

namespace {

enum Stream : std::uint64_t { kSceneStream = 1, kDepthStream = 2, kColourStream = 3 };

// Objects are placed where both cameras look.
FieldOfView sharedFieldOfView(const SensorRig& rig) {
    auto half = [](const CameraModel& c, bool x) {
        const Intrinsics& k = c.intrinsics;
        return x ? (static_cast<double>(k.width) * 0.5) / k.fx : (static_cast<double>(k.height) * 0.5) / k.fy;
    };
    return {std::min(half(rig.colour, true), half(rig.depth, true)),
            std::min(half(rig.colour, false), half(rig.depth, false))};
}

// Background behind every pixel no primitive covered: sky stays kNoHit, canopy gets its depth.
// `shade` receives the texture value, `sky` whether it is sky.
void fillBackground(const Scene& scene, const Pose& cameraFromScene, const CameraModel& camera, double skyShare,
                    SurfaceBuffer& s, std::vector<double>* shade, std::vector<std::uint8_t>* sky) {
    const Pose sceneFromCamera = cameraFromScene.inverse();
    for (int v = 0; v < s.height; ++v) {
        for (int u = 0; u < s.width; ++u) {
            const std::size_t i = s.index(u, v);
            if (s.material[i] >= 0) continue;
            const Vec3 ray = pixelRay(camera, u, v);
            const BackgroundSample b = sampleBackground(scene, sceneFromCamera.translation_mm,
                                                        sceneFromCamera.rotate(ray), skyShare);
            if (shade != nullptr) (*shade)[i] = b.shade;
            if (sky != nullptr) (*sky)[i] = b.sky ? 1 : 0;
            if (b.sky) continue;
            // Canopy wall: z in this camera's frame, facing the camera.
            const double t = (b.z_mm - sceneFromCamera.translation_mm.z) / sceneFromCamera.rotate(ray).z;
            s.z_mm[i] = t * ray.z;
            s.normal[i] = -ray;
        }
    }
}

std::uint8_t toByte(double v) { return static_cast<std::uint8_t>(std::clamp(std::floor(v + 0.5), 0.0, 255.0)); }

// Zero-mean noise of unit variance from four uniforms (arithmetic only).
double smallNoise(Random& r) {
    double s = 0.0;
    for (int i = 0; i < 4; ++i) s += r.uniform();  // a loop: operand order of + is unspecified
    return (s - 2.0) * 1.7320508075688772;
}

void shadeColour(const SceneParams& params, const SensorRig& rig, RenderedFrame& f, Random& random) {
    SurfaceBuffer s;
    castRays(f.scene, rig.trueColourFromDepth, rig.colour, s);
    const auto n = static_cast<std::size_t>(s.width) * static_cast<std::size_t>(s.height);
    std::vector<double> shade(n, 0.0);
    std::vector<std::uint8_t> sky(n, 0);
    fillBackground(f.scene, rig.trueColourFromDepth, rig.colour, params.skyShare, s, &shade, &sky);
    const LightModel light = makeLight(params.light);
    const double noise = params.faults ? params.colourNoise : 0.0;
    f.colour.assign(n, Rgb8{0, 0, 0});
    f.labels.assign(n, 0);
    f.instances = s.object;
    f.surfaceObjects = s.object;
    f.colourZ_mm.assign(s.z_mm.begin(), s.z_mm.end());
    for (int v = 0; v < s.height; ++v) {
        for (int u = 0; u < s.width; ++u) {
            const std::size_t i = s.index(u, v);
            Colour c;
            if (s.material[i] >= 0) {
                const Material& m = f.scene.materials[static_cast<std::size_t>(s.material[i])];
                c = shadeSurface(light, m, s.normal[i], pixelRay(rig.colour, u, v), s.aux_mm[i]);
                f.labels[i] = m.label;
            } else {
                c = sky[i] ? shadeSky(light, params, shade[i]) : shadeCanopy(light, params, shade[i]);
            }
            const double grain = noise > 0.0 ? smallNoise(random) * noise : 0.0;
            f.colour[i] = {toByte(c.r + grain), toByte(c.g + grain), toByte(c.b + grain)};
        }
    }
    if (params.view == View::kClose) {
        labelCloseView(f.scene, rig.colour, rig.trueColourFromDepth, f.surfaceObjects, f.colourZ_mm, f.labels,
                       f.instances);
    }
}

}  // namespace

std::uint64_t frameSeed(std::uint64_t seed, int frameIndex, std::uint64_t stream) noexcept {
    // Mixed through the generator's own SplitMix seeding: distinct streams never coincide.
    Random mix(seed ^ (static_cast<std::uint64_t>(static_cast<std::uint32_t>(frameIndex)) * 0x9e3779b97f4a7c15ULL) ^ (stream << 56));
    return mix.next();
}

RenderedFrame renderFrame(const SceneParams& params, const SensorRig& rig, std::uint64_t seed, int frameIndex) {
    RenderedFrame f;
    Random sceneRandom(frameSeed(seed, frameIndex, kSceneStream));
    f.scene = buildScene(params, sharedFieldOfView(rig), sceneRandom);

    Random colourRandom(frameSeed(seed, frameIndex, kColourStream));
    shadeColour(params, rig, f, colourRandom);

    castRays(f.scene, Pose{}, rig.depth, f.depthSurface);
    fillBackground(f.scene, Pose{}, rig.depth, params.skyShare, f.depthSurface, nullptr, nullptr);
    Random depthRandom(frameSeed(seed, frameIndex, kDepthStream));
    applyDepthFaults(f.depthSurface, f.scene, rig.depth, params, params.faults, depthRandom, f.depth_mm, f.depthFault);

    f.truth = computeTruth(frameIndex, f.scene, rig.colour, rig.trueColourFromDepth, f.surfaceObjects);
    return f;
}

}  // namespace pickline::scenegen
