// Ray casting of a scene into one pinhole camera: each primitive's screen bounding box is scanned,
// every pixel ray is intersected analytically with the primitive, and a z-buffer keeps the nearest
// surface. Pixel centres at integer coordinates, no distortion (the rig has none).
#pragma once

#include <cstdint>
#include <vector>

#include "algorithms/core/camera_model.hpp"
#include "tools/scenegen/scene.hpp"
#include "tools/scenegen/vec3.hpp"

namespace pickline::scenegen {

// What each pixel's ray hit first. Owned vectors of width * height, row-major.
struct SurfaceBuffer {
    int width = 0;
    int height = 0;
    std::vector<double> z_mm;            // along the camera's optical axis; kNoHit when nothing
    std::vector<std::uint16_t> object;   // instance id (0 for leaves and nothing)
    std::vector<std::int32_t> material;  // index in Scene::materials; -1 for nothing
    std::vector<Vec3> normal;            // unit surface normal in the camera frame, facing the camera
    std::vector<double> aux_mm;          // tubes: radius; leaves: distance from the midrib

    static constexpr double kNoHit = 1e30;

    void reset(int w, int h);
    std::size_t index(int u, int v) const noexcept {
        return static_cast<std::size_t>(v) * static_cast<std::size_t>(width) + static_cast<std::size_t>(u);
    }
};

// Renders `scene` (depth camera frame) as seen by `camera` placed at `cameraFromScene`.
void castRays(const Scene& scene, const Pose& cameraFromScene, const CameraModel& camera,
              SurfaceBuffer& out);

// The unit ray through pixel (u, v), camera frame.
Vec3 pixelRay(const CameraModel& camera, double u, double v) noexcept;

}  // namespace pickline::scenegen
