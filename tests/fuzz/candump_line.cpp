// Fuzz target: candump log lines (drivers/link/candump_log.hpp), which pickline-monitor reads from
// files anyone may hand it. Each input line is parsed; a line that parses formats back to a line
// that parses to the same frame.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string_view>

#include "drivers/link/candump_log.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    std::string_view text(reinterpret_cast<const char*>(data), size);
    while (!text.empty()) {
        const std::size_t end = text.find('\n');
        const std::string_view line = text.substr(0, end);
        text = end == std::string_view::npos ? std::string_view{} : text.substr(end + 1);
        auto rec = pickline::parseCandumpLine(line);
        if (!rec) continue;
        const pickline::CanFrame& f = rec->frame;
        PICKLINE_FUZZ_CHECK(f.length <= (f.fd ? 64u : 8u));
        PICKLINE_FUZZ_CHECK(f.id <= (f.extended ? 0x1FFFFFFFu : 0x7FFu));
        PICKLINE_FUZZ_CHECK(rec->interface[sizeof rec->interface - 1] == '\0');
        char out[192];
        const std::size_t n = pickline::formatCandumpLine(f, rec->t_us, rec->interface, out, sizeof out);
        PICKLINE_FUZZ_CHECK(n > 0);
        auto again = pickline::parseCandumpLine(std::string_view(out, n));
        PICKLINE_FUZZ_CHECK(again.has_value());
        PICKLINE_FUZZ_CHECK(again->t_us == rec->t_us && again->frame.id == f.id &&
                            again->frame.fd == f.fd && again->frame.extended == f.extended &&
                            again->frame.length == f.length &&
                            std::memcmp(again->frame.data, f.data, f.length) == 0);
    }
    return 0;
}
