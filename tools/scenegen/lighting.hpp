// The light of a scene and how a surface looks under it: sunny (hard sun from behind the camera,
// strong highlights), overcast (soft sky light from above), backlit (sun behind the tree: dark
// faces, bright rims, glowing leaves, a glaring sky). Arithmetic only, so colours are the same on
// every machine.
#pragma once

#include "algorithms/core/image_view.hpp"
#include "tools/scenegen/scene.hpp"
#include "tools/scenegen/scene_params.hpp"
#include "tools/scenegen/vec3.hpp"

namespace pickline::scenegen {

struct LightModel {
    Vec3 toSun;            // unit vector from a surface towards the sun, colour camera frame
    double ambient = 0.5;
    double diffuse = 0.5;
    double specular = 0.5;
    double rim = 0.0;            // backlight around silhouettes
    double transmission = 0.0;   // light through leaves
    Colour tint{1.0, 1.0, 1.0};  // colour of the light, multiplies the surface
    double skyGain = 1.0;        // brightness of the sky
    double canopyGain = 1.0;     // brightness of the far canopy
};

LightModel makeLight(Light light);

// The colour (0..255, before noise) of a surface point with material `m`, unit normal `n` facing the
// viewer, seen along unit `view` (from camera to surface); `aux_mm` is the leaf midrib distance.
Colour shadeSurface(const LightModel& light, const Material& m, Vec3 n, Vec3 view, double aux_mm);

Colour shadeSky(const LightModel& light, const SceneParams& params, double shade);
Colour shadeCanopy(const LightModel& light, const SceneParams& params, double shade);

}  // namespace pickline::scenegen
