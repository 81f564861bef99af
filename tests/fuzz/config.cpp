// Fuzz target: the configuration file (firmware/config), with every profile's section bound as
// the firmware binds them: parse, the checks between keys, and the effective-configuration dump.
// A parsed configuration's describe text must not be empty.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "firmware/app/profile_settings.hpp"
#include "firmware/config/config.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    pickline::ProfileSettings settings;
    const auto sections = pickline::bindProfileSections(settings);
    pickline::ParseOptions options;
    options.baseDir = "/etc/pickline";
    options.sections = sections;
    auto config = pickline::parseConfig(text, "fuzz.toml", options);
    if (!config) {
        PICKLINE_FUZZ_CHECK(config.error().message()[0] != '\0');
        return 0;
    }
    (void)pickline::validateConfig(*config);
    PICKLINE_FUZZ_CHECK(!pickline::describeConfig(*config, sections).empty());
    return 0;
}
