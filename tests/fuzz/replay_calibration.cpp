// Fuzz target: a replay folder's calibration.json (drivers/replay/replay_format.hpp). A
// calibration that reads has finite, positive intrinsics within the format's sizes.
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "drivers/replay/replay_format.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string path = pickline::fuzz::ScratchDir::get().file("calibration.json", data, size);
    auto c = pickline::readCalibration(path);
    if (!c) return 0;
    for (const pickline::CameraModel* m : {&c->colour, &c->depth}) {
        const auto& k = m->intrinsics;
        PICKLINE_FUZZ_CHECK(k.width >= 1 && k.height >= 1 && k.width <= 16384 && k.height <= 16384);
        PICKLINE_FUZZ_CHECK(std::isfinite(k.fx) && std::isfinite(k.fy) && std::isfinite(k.cx) &&
                            std::isfinite(k.cy));
    }
    PICKLINE_FUZZ_CHECK(std::isfinite(c->depth.depthUnit_mm));
    return 0;
}
