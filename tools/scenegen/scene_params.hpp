// Everything that shapes a generated scene: the crop, the sensor, the light, object counts and
// sizes, colours, camera distance and the depth-fault magnitudes. Defaults per crop come from the
// papers (each value says where); a scene file (TOML, scene_file.hpp) overrides any of them.
#pragma once

#include <cstdint>
#include <string>

#include "algorithms/core/error.hpp"

namespace pickline::scenegen {

enum class Crop : std::uint8_t { kLitchi, kGuava, kCitrus };
enum class SensorKind : std::uint8_t { kKinectV2, kD435i };
enum class Light : std::uint8_t { kSunny, kOvercast, kBacklit };
// canopy: 0.5-1.2 m (litchi branch, guava and citrus papers); far: the litchi long-range survey of
// bunches at 0.8-1.4 m, with bunch boxes in the truth; close: the litchi close shot about 100 mm
// from one bunch, with bunch and bifurcate-stem labels (REPLAY-FORMAT.md, manifest view).
enum class View : std::uint8_t { kCanopy, kFar, kClose };

const char* cropName(Crop crop) noexcept;
const char* sensorName(SensorKind sensor) noexcept;
const char* lightName(Light light) noexcept;
const char* viewName(View view) noexcept;
Expected<Crop> parseCrop(const std::string& text);
Expected<SensorKind> parseSensor(const std::string& text);
Expected<Light> parseLight(const std::string& text);
Expected<View> parseView(const std::string& text);

struct Range {
    double lo = 0.0;
    double hi = 0.0;
};
struct CountRange {
    int lo = 0;
    int hi = 0;
};
struct Colour {
    double r = 0.0;  // 0..255, linear-ish display values before lighting
    double g = 0.0;
    double b = 0.0;
};

// Depth-camera faults (DepthFaults applies them). Noise sigma = noiseBase_mm + noisePerM2_mm * z^2
// with z in metres.
struct FaultParams {
    double noiseBase_mm = 1.0;
    double noisePerM2_mm = 1.5;
    double sunNoiseFactor = 2.5;       // sigma multiplier in sunny light (guava paper Sec. 4.2: Kinect
                                       // V2 std up to 32 mm at 1 m in strong sun, Fankhauser et al.)
    double thinTwigPx = 1.6;           // twig thinner than this many depth pixels ...
    double thinTwigDropProbability = 0.65;  // ... loses its depth with this probability
    double grazingCos = 0.17;          // |cos| between surface normal and ray below this: no return
    double flyingJump_mm = 60.0;       // neighbour depth jump that makes an edge pixel "flying"
    double flyingProbability = 0.5;    // share of edge pixels that become flying pixels
    double minRange_mm = 500.0;        // sensor's near limit
    double maxRange_mm = 4500.0;       // sensor's far limit
    double misregistrationRotation_deg = 0.25;  // size of the calibration error (per sequence)
    double misregistrationTranslation_mm = 1.5;
};

struct SceneParams {
    Crop crop = Crop::kLitchi;
    SensorKind sensor = SensorKind::kKinectV2;
    Light light = Light::kOvercast;
    View view = View::kCanopy;
    bool faults = true;

    // Resolutions; 0 keeps the sensor's own (sensor_rig.hpp). Intrinsics scale with the width.
    int colourWidth = 0;
    int colourHeight = 0;
    int depthWidth = 0;
    int depthHeight = 0;

    Range distance_mm{550.0, 1100.0};  // where the fruit sits along z (litchi paper Sec. II-A: camera
                                       // 500-800 mm from the tree; working range 550-1200 mm); close
                                       // view: z of the main bunch's box front (the standoff)
    double closeAimError_mm = 10.0;    // close view: how far (each of x and y) the camera misses the
                                       // viewpoint level with the box's top, centred on it
    double backgroundDepth_mm = 2600.0;  // far canopy behind the tree
    double skyShare = 0.25;              // fraction of the background that is open sky

    // Litchi: clusters = fruit-bearing branches; guava: mother branches; citrus: fruit groups.
    CountRange clusters{3, 10};          // litchi paper Sec. III: 3-10 clusters, 6.25 on average
    CountRange fruitsPerCluster{5, 30};
    Range fruitRadius_mm{12.0, 20.0};
    Range twigRadius_mm{1.0, 3.0};       // fruit-bearing twig 2-6 mm thick
    Range twigLength_mm{90.0, 200.0};
    double twigCurl = 0.35;              // how much a twig's direction wanders per step (0 = straight)
    int fruitlessTwigs = 6;
    int mainBranches = 3;
    Range mainBranchRadius_mm{9.0, 16.0};
    int leaves = 260;
    Range leafLength_mm{50.0, 110.0};
    Range leafWidth_mm{18.0, 35.0};
    double touchingShare = 0.0;          // citrus: share of fruits placed touching a neighbour

    Colour fruitColour{170.0, 35.0, 45.0};
    double fruitColourVariation = 18.0;
    Colour twigColour{120.0, 95.0, 60.0};
    Colour mainBranchColour{95.0, 80.0, 65.0};
    Colour leafColour{45.0, 95.0, 35.0};
    Colour leafMidribColour{120.0, 150.0, 70.0};
    Colour skyColour{200.0, 215.0, 235.0};
    Colour farCanopyColour{35.0, 60.0, 30.0};
    double colourNoise = 1.2;            // sigma of per-pixel colour noise, display levels

    FaultParams fault;
    std::int64_t frameInterval_us = 33333;  // 30 fps (litchi paper Sec. II-A, Kinect V2)
};

// The built-in defaults for a crop on a sensor (the committed scenes/<crop>.toml say the same), in
// the given view.
SceneParams defaultSceneParams(Crop crop, SensorKind sensor, View view = View::kCanopy);

// Rejects impossible values: empty or inverted ranges, non-positive sizes, probabilities outside
// [0, 1], counts beyond what the generator supports.
Status validateSceneParams(const SceneParams& params);

}  // namespace pickline::scenegen
