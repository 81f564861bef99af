#include "tools/scenegen/lighting.hpp"

#include <algorithm>

namespace pickline::scenegen {

LightModel makeLight(Light light) {
    LightModel m;
    switch (light) {
        case Light::kSunny:
            m.toSun = normalised(Vec3{-0.4, -0.8, -0.45});  // high, behind the camera's left shoulder
            m.ambient = 0.38;
            m.diffuse = 0.85;
            m.specular = 0.9;
            m.tint = {1.06, 1.0, 0.9};
            m.skyGain = 1.1;
            m.canopyGain = 1.1;
            break;
        case Light::kOvercast:
            m.toSun = normalised(Vec3{0.0, -1.0, -0.25});
            m.ambient = 0.72;
            m.diffuse = 0.3;
            m.specular = 0.15;
            m.tint = {0.97, 1.0, 1.04};
            m.skyGain = 1.0;
            m.canopyGain = 0.85;
            break;
        case Light::kBacklit:
            m.toSun = normalised(Vec3{0.25, -0.45, 0.85});  // behind the tree, facing the camera
            m.ambient = 0.3;
            m.diffuse = 0.6;
            m.specular = 0.2;
            m.rim = 0.7;
            m.transmission = 0.45;
            m.tint = {1.0, 0.98, 0.92};
            m.skyGain = 1.3;
            m.canopyGain = 0.55;
            break;
    }
    return m;
}

namespace {

double clamp255(double v) { return std::clamp(v, 0.0, 255.0); }

// x^16 by repeated squaring (no pow).
double pow16(double x) {
    x *= x;
    x *= x;
    x *= x;
    return x * x;
}

}  // namespace

Colour shadeSurface(const LightModel& light, const Material& m, Vec3 n, Vec3 view, double aux_mm) {
    Colour base{m.r, m.g, m.b};
    if (m.label == 3 && aux_mm < 0.9) base = {m.midribR, m.midribG, m.midribB};
    const double lambert = std::max(0.0, dot(n, light.toSun));
    double gain = light.ambient + light.diffuse * lambert;
    // Rim light: surfaces seen edge-on against a sun behind them.
    const double edge = 1.0 + dot(n, view);  // 0 facing the camera, 1 edge-on
    gain += light.rim * edge * edge * std::max(0.0, dot(view, light.toSun));
    if (m.label == 3) gain += light.transmission * std::max(0.0, dot(view, light.toSun)) * 1.4;
    // Blinn-Phong highlight: half vector between the sun and the direction back to the camera.
    const Vec3 half = normalised(light.toSun - view);
    const double highlight = m.specular * light.specular * pow16(std::max(0.0, dot(n, half))) * 200.0;
    return {clamp255(base.r * gain * light.tint.r + highlight), clamp255(base.g * gain * light.tint.g + highlight),
            clamp255(base.b * gain * light.tint.b + highlight)};
}

Colour shadeSky(const LightModel& light, const SceneParams& params, double shade) {
    const double g = light.skyGain * (0.95 + 0.1 * shade);
    return {clamp255(params.skyColour.r * g), clamp255(params.skyColour.g * g), clamp255(params.skyColour.b * g)};
}

Colour shadeCanopy(const LightModel& light, const SceneParams& params, double shade) {
    const double g = light.canopyGain * (0.6 + 0.8 * shade);
    return {clamp255(params.farCanopyColour.r * g), clamp255(params.farCanopyColour.g * g),
            clamp255(params.farCanopyColour.b * g)};
}

}  // namespace pickline::scenegen
