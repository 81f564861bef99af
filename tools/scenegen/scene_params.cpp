#include "tools/scenegen/scene_params.hpp"

namespace pickline::scenegen {

const char* cropName(Crop crop) noexcept {
    switch (crop) {
        case Crop::kLitchi: return "litchi";
        case Crop::kGuava: return "guava";
        case Crop::kCitrus: return "citrus";
    }
    return "?";
}

const char* sensorName(SensorKind sensor) noexcept {
    switch (sensor) {
        case SensorKind::kKinectV2: return "kinect-v2";
        case SensorKind::kD435i: return "d435i";
    }
    return "?";
}

const char* lightName(Light light) noexcept {
    switch (light) {
        case Light::kSunny: return "sunny";
        case Light::kOvercast: return "overcast";
        case Light::kBacklit: return "backlit";
    }
    return "?";
}

const char* viewName(View view) noexcept {
    switch (view) {
        case View::kCanopy: return "canopy";
        case View::kFar: return "far";
        case View::kClose: return "close";
    }
    return "?";
}

Expected<View> parseView(const std::string& text) {
    for (View v : {View::kCanopy, View::kFar, View::kClose}) {
        if (text == viewName(v)) return v;
    }
    return PICKLINE_FAIL(ErrorCode::kInvalidArgument, "view '%s' unknown: use canopy, far or close", text.c_str());
}

Expected<Crop> parseCrop(const std::string& text) {
    for (Crop c : {Crop::kLitchi, Crop::kGuava, Crop::kCitrus}) {
        if (text == cropName(c)) return c;
    }
    return PICKLINE_FAIL(ErrorCode::kInvalidArgument,
                         "crop '%s' unknown: use litchi, guava or citrus", text.c_str());
}

Expected<SensorKind> parseSensor(const std::string& text) {
    for (SensorKind s : {SensorKind::kKinectV2, SensorKind::kD435i}) {
        if (text == sensorName(s)) return s;
    }
    return PICKLINE_FAIL(ErrorCode::kInvalidArgument,
                         "sensor '%s' unknown: use kinect-v2 or d435i", text.c_str());
}

Expected<Light> parseLight(const std::string& text) {
    for (Light l : {Light::kSunny, Light::kOvercast, Light::kBacklit}) {
        if (text == lightName(l)) return l;
    }
    return PICKLINE_FAIL(ErrorCode::kInvalidArgument,
                         "light '%s' unknown: use sunny, overcast or backlit", text.c_str());
}

namespace {

void applySensorFaults(SensorKind sensor, FaultParams& f) {
    if (sensor == SensorKind::kKinectV2) {
        // Time of flight: about 1.5 mm at 1 m indoors (citrus paper Sec. 2.1: precision below 2 mm),
        // mixed-pixel edges, 0.5-4.5 m range.
        f.noiseBase_mm = 1.0;
        f.noisePerM2_mm = 1.5;
        f.sunNoiseFactor = 2.5;
        f.thinTwigPx = 1.6;
        f.flyingProbability = 0.5;
        f.minRange_mm = 500.0;
        f.maxRange_mm = 4500.0;
    } else {
        // Active stereo (50 mm baseline): error grows with z^2 / (f * baseline), about 3.5 mm at
        // 1 m for 0.08 px subpixel matching; thin structures vanish first; 0.28-10 m range.
        f.noiseBase_mm = 0.5;
        f.noisePerM2_mm = 3.5;
        f.sunNoiseFactor = 1.3;
        f.thinTwigPx = 2.2;
        f.flyingProbability = 0.3;
        f.minRange_mm = 280.0;
        f.maxRange_mm = 10000.0;
    }
}

void applyGuava(SceneParams& p) {
    // Guava paper Sec. 2.1: Kinect V2 at least 550 mm from the tree; fruits 30-45 mm radius,
    // green-yellow, hanging from mother branches.
    p.distance_mm = {550.0, 1000.0};
    p.clusters = {2, 4};
    p.fruitsPerCluster = {1, 4};
    p.fruitRadius_mm = {30.0, 45.0};
    p.twigRadius_mm = {4.0, 8.0};
    p.twigLength_mm = {260.0, 460.0};
    p.twigCurl = 0.12;
    p.fruitlessTwigs = 3;
    p.mainBranches = 1;
    p.mainBranchRadius_mm = {12.0, 20.0};
    p.leaves = 70;
    p.leafLength_mm = {80.0, 140.0};
    p.leafWidth_mm = {35.0, 60.0};
    p.fruitColour = {165.0, 190.0, 75.0};
    p.fruitColourVariation = 14.0;
    p.leafColour = {50.0, 100.0, 40.0};
}

void applyCitrus(SceneParams& p) {
    // Citrus paper Sec. 2.1: Kinect V2 about 600 mm in front of the tree; fruits 25-40 mm radius,
    // orange, partly hidden by leaves, some touching.
    p.distance_mm = {500.0, 900.0};
    p.clusters = {3, 6};
    p.fruitsPerCluster = {1, 3};
    p.fruitRadius_mm = {25.0, 40.0};
    p.twigRadius_mm = {1.5, 2.5};
    p.twigLength_mm = {40.0, 80.0};
    p.twigCurl = 0.25;
    p.fruitlessTwigs = 4;
    p.mainBranches = 1;
    p.mainBranchRadius_mm = {10.0, 16.0};
    p.leaves = 220;
    p.leafLength_mm = {60.0, 100.0};
    p.leafWidth_mm = {28.0, 45.0};
    p.touchingShare = 0.4;
    p.fruitColour = {235.0, 130.0, 25.0};
    p.fruitColourVariation = 14.0;
    p.leafColour = {35.0, 80.0, 30.0};
}

// Litchi long/close paper Sec. 3.3.3: the D435i 100 mm from the bunch's smallest enclosing box,
// level with its top surface; the fruit-bearing stem in the upper part of the frame, some fruits
// below it. One main bunch and up to two neighbours in part.
void applyClose(SceneParams& p) {
    p.distance_mm = {90.0, 115.0};   // the standoff, 100 mm, give or take the survey's box error
    p.closeAimError_mm = 10.0;       // hand-eye error under 6 mm (Table 1) plus the box's error
    p.backgroundDepth_mm = 900.0;    // the rest of the tree behind the bunch
    p.skyShare = 0.15;
    p.clusters = {1, 3};             // the main bunch and 0-2 neighbours
    p.fruitsPerCluster = {5, 20};
    p.twigRadius_mm = {1.2, 2.5};    // fruit-bearing stem 2.4-5 mm thick
    p.twigLength_mm = {80.0, 140.0}; // stem above the main fork: it leaves the top of the frame
    p.twigCurl = 0.15;
    p.fruitlessTwigs = 2;            // behind the bunch
    p.mainBranches = 0;              // out of view above
    p.leaves = 30;
    // D400 series datasheet: the minimum depth (min-Z) falls with the depth resolution, about
    // 280 mm at 1280x720 and 105 mm at 424x240. The close shot uses 424x240 so that the stem,
    // 120-170 mm away, has depth; the front of the nearest fruits (about 100 mm) has none.
    p.depthWidth = 424;
    p.depthHeight = 240;
    p.fault.minRange_mm = 105.0;
}

}  // namespace

SceneParams defaultSceneParams(Crop crop, SensorKind sensor, View view) {
    SceneParams p;
    p.crop = crop;
    p.sensor = sensor;
    p.view = view;
    if (crop == Crop::kGuava) applyGuava(p);
    if (crop == Crop::kCitrus) applyCitrus(p);
    if (view == View::kFar) {
        // Litchi long/close paper: the far stage surveys bunches from 0.8-1.4 m; the tree fills more
        // of the view, so more leaves.
        p.distance_mm = {800.0, 1400.0};
        p.backgroundDepth_mm = 3200.0;
        p.leaves = 420;
        p.mainBranches = 4;
        p.fruitlessTwigs = 10;
    }
    applySensorFaults(sensor, p.fault);
    if (view == View::kClose) applyClose(p);
    return p;
}

namespace {

Status checkRange(const Range& r, double min, double max, const char* what) {
    if (!(r.lo >= min && r.hi <= max && r.lo <= r.hi)) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange, "%s [%g, %g] must lie within [%g, %g], low <= high",
                             what, r.lo, r.hi, min, max);
    }
    return {};
}

Status checkCount(const CountRange& r, int min, int max, const char* what) {
    if (!(r.lo >= min && r.hi <= max && r.lo <= r.hi)) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange, "%s [%d, %d] must lie within [%d, %d], low <= high",
                             what, r.lo, r.hi, min, max);
    }
    return {};
}

Status checkValue(double v, double min, double max, const char* what) {
    if (!(v >= min && v <= max)) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange, "%s %g must lie within [%g, %g]", what, v, min, max);
    }
    return {};
}

Status checkColour(const Colour& c, const char* what) {
    if (!(c.r >= 0 && c.r <= 255 && c.g >= 0 && c.g <= 255 && c.b >= 0 && c.b <= 255)) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange, "%s (%g, %g, %g) must be within 0..255", what,
                             c.r, c.g, c.b);
    }
    return {};
}

Status checkSizes(const SceneParams& p) {
    for (int v : {p.colourWidth, p.colourHeight, p.depthWidth, p.depthHeight}) {
        if (v < 0 || v > 8192) {
            return PICKLINE_FAIL(ErrorCode::kOutOfRange, "image size %d must be 0 (sensor default) "
                                 "or 1..8192", v);
        }
    }
    if ((p.colourWidth == 0) != (p.colourHeight == 0) || (p.depthWidth == 0) != (p.depthHeight == 0)) {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument,
                             "give both width and height of a camera, or neither");
    }
    return {};
}

}  // namespace

Status validateSceneParams(const SceneParams& p) {
    if (p.view != View::kCanopy && p.crop != Crop::kLitchi) {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument, "view %s is rendered for litchi only, not %s",
                             viewName(p.view), cropName(p.crop));
    }
    if (p.view == View::kClose && p.sensor != SensorKind::kD435i) {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument,
                             "view close is rendered for the d435i only: the %s measures no depth at 100 mm",
                             sensorName(p.sensor));
    }
    PICKLINE_TRY(checkValue(p.closeAimError_mm, 0.0, 100.0, "close_aim_error_mm"));
    PICKLINE_TRY(checkSizes(p));
    PICKLINE_TRY(checkRange(p.distance_mm, 50.0, 5000.0, "distance_mm"));
    PICKLINE_TRY(checkValue(p.backgroundDepth_mm, p.distance_mm.hi + 100.0, 20000.0,
                            "background_depth_mm (beyond distance_mm)"));
    PICKLINE_TRY(checkValue(p.skyShare, 0.0, 1.0, "sky_share"));
    PICKLINE_TRY(checkCount(p.clusters, 0, 64, "clusters"));
    PICKLINE_TRY(checkCount(p.fruitsPerCluster, 0, 64, "fruits_per_cluster"));
    PICKLINE_TRY(checkRange(p.fruitRadius_mm, 1.0, 200.0, "fruit radius_mm"));
    PICKLINE_TRY(checkRange(p.twigRadius_mm, 0.2, 50.0, "twig radius_mm"));
    PICKLINE_TRY(checkRange(p.twigLength_mm, 10.0, 2000.0, "twig length_mm"));
    PICKLINE_TRY(checkValue(p.twigCurl, 0.0, 2.0, "twig curl"));
    PICKLINE_TRY(checkValue(p.fruitlessTwigs, 0, 256, "fruitless_twigs"));
    PICKLINE_TRY(checkValue(p.mainBranches, 0, 16, "main_branches"));
    PICKLINE_TRY(checkRange(p.mainBranchRadius_mm, 1.0, 200.0, "main branch radius_mm"));
    PICKLINE_TRY(checkValue(p.leaves, 0, 4000, "leaves"));
    PICKLINE_TRY(checkRange(p.leafLength_mm, 5.0, 500.0, "leaf length_mm"));
    PICKLINE_TRY(checkRange(p.leafWidth_mm, 2.0, 300.0, "leaf width_mm"));
    PICKLINE_TRY(checkValue(p.touchingShare, 0.0, 1.0, "touching_share"));
    PICKLINE_TRY(checkValue(p.fruitColourVariation, 0.0, 100.0, "fruit colour_variation"));
    PICKLINE_TRY(checkValue(p.colourNoise, 0.0, 40.0, "colour_noise"));
    PICKLINE_TRY(checkColour(p.fruitColour, "fruit colour"));
    PICKLINE_TRY(checkColour(p.twigColour, "twig colour"));
    PICKLINE_TRY(checkColour(p.mainBranchColour, "main branch colour"));
    PICKLINE_TRY(checkColour(p.leafColour, "leaf colour"));
    PICKLINE_TRY(checkColour(p.leafMidribColour, "leaf midrib colour"));
    PICKLINE_TRY(checkColour(p.skyColour, "sky colour"));
    PICKLINE_TRY(checkColour(p.farCanopyColour, "far canopy colour"));
    const FaultParams& f = p.fault;
    PICKLINE_TRY(checkValue(f.noiseBase_mm, 0.0, 100.0, "noise_base_mm"));
    PICKLINE_TRY(checkValue(f.noisePerM2_mm, 0.0, 100.0, "noise_per_m2_mm"));
    PICKLINE_TRY(checkValue(f.sunNoiseFactor, 1.0, 20.0, "sun_noise_factor"));
    PICKLINE_TRY(checkValue(f.thinTwigPx, 0.0, 20.0, "thin_twig_px"));
    PICKLINE_TRY(checkValue(f.thinTwigDropProbability, 0.0, 1.0, "thin_twig_drop_probability"));
    PICKLINE_TRY(checkValue(f.grazingCos, 0.0, 1.0, "grazing_cos"));
    PICKLINE_TRY(checkValue(f.flyingJump_mm, 1.0, 10000.0, "flying_jump_mm"));
    PICKLINE_TRY(checkValue(f.flyingProbability, 0.0, 1.0, "flying_probability"));
    PICKLINE_TRY(checkValue(f.minRange_mm, 0.0, 10000.0, "min_range_mm"));
    PICKLINE_TRY(checkValue(f.maxRange_mm, f.minRange_mm + 1.0, 65535.0, "max_range_mm"));
    PICKLINE_TRY(checkValue(f.misregistrationRotation_deg, 0.0, 5.0, "misregistration_rotation_deg"));
    PICKLINE_TRY(checkValue(f.misregistrationTranslation_mm, 0.0, 50.0,
                            "misregistration_translation_mm"));
    PICKLINE_TRY(checkValue(static_cast<double>(p.frameInterval_us), 1.0, 1e7, "frame_interval_us"));
    return {};
}

}  // namespace pickline::scenegen
