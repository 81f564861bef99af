// Fuzz target: a replay folder's manifest.json (drivers/replay/replay_format.hpp), read from a
// file as the replay camera reads it. A manifest that reads obeys the format's rules.
#include <cstddef>
#include <cstdint>

#include "drivers/replay/replay_format.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    auto& dir = pickline::fuzz::ScratchDir::get();
    dir.file("manifest.json", data, size);
    auto m = pickline::readManifest(dir.path());
    if (!m) return 0;
    PICKLINE_FUZZ_CHECK(!m->frames.empty() && m->version == pickline::kReplayFormatVersion);
    for (std::size_t i = 1; i < m->frames.size(); ++i) {
        PICKLINE_FUZZ_CHECK(m->frames[i].t_us > m->frames[i - 1].t_us);
    }
    return 0;
}
