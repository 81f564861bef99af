// pickline-scenegen: renders a replay folder of synthetic RGB-D frames with exact ground truth.
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <string>

#include "tools/scenegen/replay_writer.hpp"
#include "tools/scenegen/scene_file.hpp"

namespace {

using namespace pickline;
using namespace pickline::scenegen;

constexpr const char* kUsage =
    "usage: pickline-scenegen --crop litchi|guava|citrus --sensor kinect-v2|d435i --seed N --frames N\n"
    "                         --out DIR [--scene FILE.toml] [--light sunny|overcast|backlit]\n"
    "                         [--view canopy|far|close] [--no-faults] [--quiet]\n"
    "       (--view close is litchi on the d435i, which it takes without --sensor)\n";

struct Options {
    std::optional<Crop> crop;
    std::optional<SensorKind> sensor;
    std::optional<Light> light;
    std::optional<View> view;
    std::uint64_t seed = 0;
    int frames = 1;
    std::string out;
    std::string scene;
    bool noFaults = false;
    bool quiet = false;
};

bool parseUnsigned(const char* text, unsigned long long max, unsigned long long& out) {
    if (text == nullptr || *text == '\0' || *text == '-') return false;
    char* end = nullptr;
    errno = 0;
    out = std::strtoull(text, &end, 10);
    return errno == 0 && *end == '\0' && out <= max;
}

template <typename T>
bool take(const Expected<T>& parsed, std::optional<T>& slot) {
    if (!parsed) {
        std::fprintf(stderr, "pickline-scenegen: %s\n", parsed.error().message());
        return false;
    }
    slot = *parsed;
    return true;
}

bool parseArguments(int argc, char** argv, Options& o) {
    bool haveSeed = false, haveOut = false;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        const char* value = i + 1 < argc ? argv[i + 1] : nullptr;
        unsigned long long n = 0;
        if (a == "--no-faults") { o.noFaults = true; continue; }
        if (a == "--quiet") { o.quiet = true; continue; }
        if (a == "--help" || a == "-h") { std::fputs(kUsage, stdout); std::exit(0); }
        if (value == nullptr) { std::fprintf(stderr, "pickline-scenegen: %s needs a value\n%s", a.c_str(), kUsage); return false; }
        ++i;
        if (a == "--crop") { if (!take(parseCrop(value), o.crop)) return false; }
        else if (a == "--sensor") { if (!take(parseSensor(value), o.sensor)) return false; }
        else if (a == "--light") { if (!take(parseLight(value), o.light)) return false; }
        else if (a == "--view") { if (!take(parseView(value), o.view)) return false; }
        else if (a == "--scene") { o.scene = value; }
        else if (a == "--out") { o.out = value; haveOut = true; }
        else if (a == "--seed") {
            if (!parseUnsigned(value, ~0ULL, n)) { std::fprintf(stderr, "pickline-scenegen: --seed %s is not a non-negative integer\n", value); return false; }
            o.seed = n;
            haveSeed = true;
        } else if (a == "--frames") {
            if (!parseUnsigned(value, 100000, n) || n == 0) { std::fprintf(stderr, "pickline-scenegen: --frames %s must be 1..100000\n", value); return false; }
            o.frames = static_cast<int>(n);
        } else {
            std::fprintf(stderr, "pickline-scenegen: unknown option %s\n%s", a.c_str(), kUsage);
            return false;
        }
    }
    if (!haveSeed || !haveOut) {
        std::fprintf(stderr, "pickline-scenegen: --seed and --out are required\n%s", kUsage);
        return false;
    }
    return true;
}

void reportFrame(void* context, int index, std::int64_t render_us) {
    const auto* o = static_cast<const Options*>(context);
    if (!o->quiet) std::fprintf(stderr, "frame %d rendered in %.3f s\n", index, static_cast<double>(render_us) * 1e-6);
}

}  // namespace

int main(int argc, char** argv) {
    Options o;
    if (!parseArguments(argc, argv, o)) return 2;
    Expected<SceneParams> params = loadSceneParams(o.scene, o.crop, o.sensor, o.view);
    if (!params) {
        std::fprintf(stderr, "pickline-scenegen: %s\n", params.error().message());
        return 2;
    }
    if (o.light) params->light = *o.light;
    if (o.noFaults) params->faults = false;
    const Status s = writeReplay(*params, o.seed, o.frames, o.out, &reportFrame, &o);
    if (!s) {
        std::fprintf(stderr, "pickline-scenegen: %s\n", s.error().message());
        return 1;
    }
    if (!o.quiet) std::fprintf(stderr, "wrote %d frame(s) of %s on %s to %s\n", o.frames, cropName(params->crop),
                               sensorName(params->sensor), o.out.c_str());
    return 0;
}
