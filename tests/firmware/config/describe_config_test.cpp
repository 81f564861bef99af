// describeConfig: one `section.key = value` line per key, which reads back as the same config.
#include <sstream>
#include <string>

#include "firmware/config/config_schema.hpp"
#include "tests/firmware/config/config_test_util.hpp"

namespace pickline {
namespace {

using test::parseOk;
using ::testing::HasSubstr;

std::size_t keyCount() {
    std::size_t n = 0;
    for (const SectionSpec& s : builtinSections()) {
        n += s.keys.size();
    }
    return n;
}

TEST(DescribeConfig, DefaultsOneLinePerKey) {
    const std::string text = describeConfig(Config{});
    std::istringstream lines(text);
    std::string line;
    std::size_t n = 0;
    while (std::getline(lines, line)) {
        EXPECT_THAT(line, ::testing::MatchesRegex("[a-z_]+\\.[a-z_0-9]+ = .+")) << line;
        ++n;
    }
    EXPECT_EQ(n, keyCount());
    EXPECT_THAT(text, HasSubstr("camera.source = \"replay\"\n"));
    EXPECT_THAT(text, HasSubstr("camera.replay_dir = \"\"\n"));
    EXPECT_THAT(text, HasSubstr("camera.paced = false\n"));
    EXPECT_THAT(text, HasSubstr("limits.max_png_bytes = 16777216\n"));
    EXPECT_THAT(text, HasSubstr("registration.min_depth_mm = 550.0\n"));
    EXPECT_THAT(text, HasSubstr("link.can_base_id = 768\n"));
    EXPECT_THAT(text, HasSubstr("gpio.trigger_line = -1\n"));
    EXPECT_THAT(text, HasSubstr("trigger.mode = \"free_run\"\n"));
}

TEST(DescribeConfig, ShowsParsedValues) {
    const Config c = parseOk(
        "[camera]\nsource = \"v4l2\"\n[registration]\nmax_depth_mm = 1234.5\n"
        "[pipeline]\nmodel_path = 'C:\\models\\a \"b\".onnx'\n");
    const std::string text = describeConfig(c);
    EXPECT_THAT(text, HasSubstr("camera.source = \"v4l2\"\n"));
    EXPECT_THAT(text, HasSubstr("registration.max_depth_mm = 1234.5\n"));
    EXPECT_THAT(text, HasSubstr("pipeline.model_path = \"C:\\\\models\\\\a \\\"b\\\".onnx\"\n"));
}

TEST(DescribeConfig, ReadsBackAsTheSameConfiguration) {
    const Config c = parseOk(
        "[camera]\nsource = \"libcamera\"\nframe_timeout_ms = 90\n"
        "[gpio]\nchip = \"gpiochip4\"\nready_line = 3\n"
        "[registration]\nmin_depth_mm = 600.25\n"
        "[trigger]\nmode = \"gpio\"\n");
    const std::string once = describeConfig(c);
    const auto again = parseConfig(once, "described");
    ASSERT_TRUE(again.has_value()) << again.error().message();
    EXPECT_EQ(describeConfig(*again), once);
}

}  // namespace
}  // namespace pickline
