#include "tools/scenegen/sensor_rig.hpp"

#include "algorithms/core/random.hpp"
#include "tools/scenegen/fixed_trig.hpp"

namespace pickline::scenegen {

namespace {

struct NominalCamera {
    int width;
    int height;
    double fx;
    double fy;
    double cx;
    double cy;
};

// Kinect V2: colour 1920x1080 (about 84 x 53 degrees), depth 512x424 (70 x 60 degrees); the
// colour camera sits about 52 mm to the side of the IR camera (litchi paper Sec. II-A).
constexpr NominalCamera kKinectColour{1920, 1080, 1060.0, 1060.0, 959.5, 539.5};
constexpr NominalCamera kKinectDepth{512, 424, 365.0, 365.0, 255.5, 211.5};
constexpr double kKinectBaseline_mm = 52.0;
// RealSense D435i: colour 1280x720 (69 x 42 degrees), depth 848x480 (87 x 58 degrees) from the
// left IR imager; the colour imager is about 15 mm from it.
constexpr NominalCamera kD435Colour{1280, 720, 920.0, 920.0, 639.5, 359.5};
constexpr NominalCamera kD435Depth{848, 480, 424.0, 424.0, 423.5, 239.5};
constexpr double kD435Baseline_mm = 15.0;

// The nominal camera scaled to `width` x `height` (the focal length follows the width, so a small
// test image keeps the field of view).
CameraModel scaled(const NominalCamera& n, int width, int height) {
    CameraModel m;
    if (width == 0) {
        width = n.width;
        height = n.height;
    }
    const double s = static_cast<double>(width) / static_cast<double>(n.width);
    m.intrinsics.width = width;
    m.intrinsics.height = height;
    m.intrinsics.fx = n.fx * s;
    m.intrinsics.fy = n.fy * s;
    // Pixel centres at integers: the optical axis through the middle of the image.
    m.intrinsics.cx = (static_cast<double>(width) - 1.0) * 0.5;
    m.intrinsics.cy = (static_cast<double>(height) - 1.0) * 0.5;
    m.depthUnit_mm = 1.0;
    return m;
}

Vec3 randomUnit(Random& random) {
    for (;;) {
        const Vec3 v{random.uniform(-1.0, 1.0), random.uniform(-1.0, 1.0), random.uniform(-1.0, 1.0)};
        const double n2 = dot(v, v);
        if (n2 > 0.01 && n2 <= 1.0) return normalised(v);
    }
}

}  // namespace

Mat3 axisAngle(Vec3 axis, double angle_rad) noexcept {
    const Vec3 a = normalised(axis);
    const double c = fixedCos(angle_rad);
    const double s = fixedSin(angle_rad);
    const double t = 1.0 - c;
    Mat3 r;
    r.m[0] = c + a.x * a.x * t;
    r.m[1] = a.x * a.y * t - a.z * s;
    r.m[2] = a.x * a.z * t + a.y * s;
    r.m[3] = a.y * a.x * t + a.z * s;
    r.m[4] = c + a.y * a.y * t;
    r.m[5] = a.y * a.z * t - a.x * s;
    r.m[6] = a.z * a.x * t - a.y * s;
    r.m[7] = a.z * a.y * t + a.x * s;
    r.m[8] = c + a.z * a.z * t;
    return r;
}

SensorRig makeSensorRig(const SceneParams& params, std::uint64_t sequenceSeed) {
    const bool kinect = params.sensor == SensorKind::kKinectV2;
    SensorRig rig;
    rig.colour = scaled(kinect ? kKinectColour : kD435Colour, params.colourWidth, params.colourHeight);
    rig.depth = scaled(kinect ? kKinectDepth : kD435Depth, params.depthWidth, params.depthHeight);
    rig.nominalColourFromDepth.translation_mm = {kinect ? kKinectBaseline_mm : kD435Baseline_mm, 0.0, 0.0};

    if (!params.faults) {
        rig.trueColourFromDepth = rig.nominalColourFromDepth;
        return rig;
    }
    // The sequence's calibration error: one small rotation about a random axis and one small
    // shift in a random direction, both of the configured size.
    Random random(sequenceSeed ^ 0x6d69737265670000ULL);
    const double angle_rad = params.fault.misregistrationRotation_deg * (kPi / 180.0);
    const Mat3 error = axisAngle(randomUnit(random), angle_rad);
    const Vec3 shift = randomUnit(random) * params.fault.misregistrationTranslation_mm;
    rig.trueColourFromDepth.rotation = error * rig.nominalColourFromDepth.rotation;
    rig.trueColourFromDepth.translation_mm = rig.nominalColourFromDepth.translation_mm + shift;
    return rig;
}

}  // namespace pickline::scenegen
