// Each kind of bad configuration text gets its own case: the failure, its code, and a message that
// names the problem, the key and its line. (File-level failures: load_config_test.cpp; checks
// between keys: validate_config_test.cpp.)
#include <gtest/gtest.h>

#include <string>

#include "tests/firmware/config/config_test_util.hpp"

namespace pickline {
namespace {

using test::parseFailure;
using ::testing::HasSubstr;

TEST(ConfigParseErrors, WrongTypeStringForInteger) {
    const std::string m = parseFailure(
        "[camera]\n"
        "source = \"replay\"\n"
        "frame_timeout_ms = \"fast\"\n",
        ErrorCode::kFormat);
    EXPECT_THAT(m, HasSubstr("pickline.toml:3: camera.frame_timeout_ms"));
    EXPECT_THAT(m, HasSubstr("must be a plain number of ms, not the string \"fast\""));
}

TEST(ConfigParseErrors, WrongTypeStringForBool) {
    const std::string m = parseFailure("[camera]\npaced = \"yes\"\n", ErrorCode::kFormat);
    EXPECT_THAT(m, HasSubstr("pickline.toml:2: camera.paced must be true or false, got a string"));
}

TEST(ConfigParseErrors, WrongTypeArrayForNumber) {
    const std::string m = parseFailure("[limits]\n\nframe_ring = [4, 8]\n", ErrorCode::kFormat);
    EXPECT_THAT(m,
                HasSubstr("pickline.toml:3: limits.frame_ring must be an integer (frames), got an "
                          "array"));
}

TEST(ConfigParseErrors, WrongTypeNumberForEnum) {
    const std::string m = parseFailure("[link]\nkind = 2\n", ErrorCode::kFormat);
    EXPECT_THAT(m, HasSubstr("pickline.toml:2: link.kind must be a string, got an integer; one of "
                             "none, serial, can"));
}

TEST(ConfigParseErrors, FractionForWholeNumber) {
    const std::string m = parseFailure("[limits]\nmax_points = 2500.5\n", ErrorCode::kFormat);
    EXPECT_THAT(m, HasSubstr("pickline.toml:2: limits.max_points must be a whole number (points), "
                             "got 2500.5"));
}

TEST(ConfigParseErrors, QuotedNumber) {
    const std::string m = parseFailure("[limits]\nmax_lines = \"16\"\n", ErrorCode::kFormat);
    EXPECT_THAT(m, HasSubstr("pickline.toml:2: limits.max_lines"));
    EXPECT_THAT(m, HasSubstr("write 16 without quotes"));
}

TEST(ConfigParseErrors, OutOfRange) {
    const std::string m = parseFailure("[limits]\nframe_ring = 1000\n", ErrorCode::kOutOfRange);
    EXPECT_THAT(m, HasSubstr("pickline.toml:2: limits.frame_ring = 1000 frames is out of range "
                             "[2, 64] frames"));
}

TEST(ConfigParseErrors, OutOfRangeNegative) {
    const std::string m =
        parseFailure("[gpio]\nchip = \"gpiochip0\"\nready_line = -5\n", ErrorCode::kOutOfRange);
    EXPECT_THAT(m, HasSubstr("pickline.toml:3: gpio.ready_line = -5 line is out of range "
                             "[-1, 1023]"));
}

TEST(ConfigParseErrors, StringTooLong) {
    const std::string m =
        parseFailure("[link]\ncan_interface = \"a-very-long-can-name\"\n", ErrorCode::kOutOfRange);
    EXPECT_THAT(m, HasSubstr("pickline.toml:2: link.can_interface is 20 characters long; at most "
                             "15"));
}

TEST(ConfigParseErrors, UnknownKeySuggestsNearest) {
    const std::string m = parseFailure(
        "[registration]\n"
        "min_depth_mm = 550\n"
        "max_depth = 1200\n",
        ErrorCode::kInvalidArgument);
    EXPECT_THAT(m, HasSubstr("pickline.toml:3: unknown key registration.max_depth; did you mean "
                             "max_depth_mm?"));
}

TEST(ConfigParseErrors, UnknownKeyTypo) {
    const std::string m = parseFailure("[camera]\nsorce = \"v4l2\"\n", ErrorCode::kInvalidArgument);
    EXPECT_THAT(m, HasSubstr("pickline.toml:2: unknown key camera.sorce; did you mean source?"));
}

TEST(ConfigParseErrors, KeyInWrongSection) {
    const std::string m =
        parseFailure("[camera]\nmax_depth_mm = 1200\n", ErrorCode::kInvalidArgument);
    EXPECT_THAT(m, HasSubstr("pickline.toml:2: unknown key camera.max_depth_mm; max_depth_mm "
                             "belongs in [registration]"));
}

TEST(ConfigParseErrors, KeyOutsideAnySection) {
    const std::string m =
        parseFailure("source = \"replay\"\n[camera]\n", ErrorCode::kInvalidArgument);
    EXPECT_THAT(m, HasSubstr("pickline.toml:1: unknown key source outside any section; it belongs "
                             "in [camera]"));
}

TEST(ConfigParseErrors, UnknownSectionSuggestsNearest) {
    const std::string m = parseFailure(
        "[camera]\nsource = \"replay\"\n\n[registraton]\n"
        "min_depth_mm = 550\n",
        ErrorCode::kInvalidArgument);
    EXPECT_THAT(m, HasSubstr("pickline.toml:4: unknown section [registraton]; did you mean "
                             "[registration]?"));
}

TEST(ConfigParseErrors, UnknownSectionListsKnownOnes) {
    const std::string m = parseFailure("[wheels]\nspeed = 3\n", ErrorCode::kInvalidArgument);
    EXPECT_THAT(m, HasSubstr("pickline.toml:1: unknown section [wheels]; known sections: camera, "
                             "limits, registration, pipeline, link, gpio, output, trigger"));
}

TEST(ConfigParseErrors, NestedTableInSection) {
    const std::string m = parseFailure("[camera]\nsource = \"replay\"\n[camera.extra]\nx = 1\n",
                                       ErrorCode::kInvalidArgument);
    EXPECT_THAT(m, HasSubstr("pickline.toml:3: unknown table camera.extra; [camera] holds plain "
                             "keys only"));
}

TEST(ConfigParseErrors, SectionThatIsNotATable) {
    const std::string m = parseFailure("camera = 3\n", ErrorCode::kFormat);
    EXPECT_THAT(m, HasSubstr("pickline.toml:1: camera must be a [camera] table, not an integer"));
    const std::string a = parseFailure("[[camera]]\nsource = \"replay\"\n", ErrorCode::kFormat);
    EXPECT_THAT(a, HasSubstr("pickline.toml:1: camera must be a [camera] table, not an array"));
}

TEST(ConfigParseErrors, EmptyFile) {
    EXPECT_THAT(parseFailure("", ErrorCode::kFormat),
                HasSubstr("pickline.toml: empty file (0 bytes, no settings)"));
    EXPECT_THAT(parseFailure(" \n\t\r\n", ErrorCode::kFormat),
                HasSubstr("pickline.toml: empty file (5 bytes, no settings)"));
}

TEST(ConfigParseErrors, OnlyComments) {
    EXPECT_THAT(parseFailure("# nothing here\n\n# nor here\n", ErrorCode::kFormat),
                HasSubstr("pickline.toml: empty configuration (only comments or blank lines)"));
}

TEST(ConfigParseErrors, BinaryGarbage) {
    const std::string garbage(
        "[camera]\nsource = \"replay\"\n\x7f"
        "ELF\x02\x01\x01\0\0\0",
        37);
    const std::string m = parseFailure(garbage, ErrorCode::kParse);
    EXPECT_THAT(m, HasSubstr("pickline.toml:3: binary data (byte 0x7f at offset 27); not a TOML "
                             "text file"));
}

TEST(ConfigParseErrors, BinaryNulByte) {
    const std::string m = parseFailure(std::string("\0\0\0\0", 4), ErrorCode::kParse);
    EXPECT_THAT(m, HasSubstr("pickline.toml:1: binary data (byte 0x00 at offset 0)"));
}

TEST(ConfigParseErrors, InvalidUtf8) {
    const std::string m = parseFailure("[camera]\nsource = \"\xff\xfe\"\n", ErrorCode::kParse);
    EXPECT_THAT(m, HasSubstr("pickline.toml:2: malformed TOML"));
    EXPECT_THAT(m, HasSubstr("not UTF-8 text"));
}

// Debian's toml++ 3.3.0 reaches undefined behaviour on some non-ASCII code points outside
// strings and comments (found by tests/fuzz/config): UTF-8 is refused outside comments.
TEST(ConfigParseErrors, NonAsciiOutsideCommentsIsRefused) {
    for (const char* text : {"[\xef\xb3\xbfmc=hq\n", "\xcc\xaa", "[camera]\nsource = \"r\xc3\xa9play\"\n",
                             "[camera]\ns = \"\"\"\\\n\xc2\xa7\"\"\"\n", "[camera]\nsource = 'x # \xc2\xa7'\n"}) {
        const std::string m = parseFailure(text, ErrorCode::kParse);
        EXPECT_THAT(m, HasSubstr("outside a comment; the configuration is ASCII")) << text;
    }
}

TEST(ConfigParseErrors, Utf8InCommentsIsFine) {
    const auto c = parseConfig("# r\xc3\xa9glage \xc2\xb1 5 \xc2\xb0\n[camera] # \xe2\x80\x94 \"quoted\n"
                               "frame_timeout_ms = 100 # ms \xc2\xb7\n",
                               "pickline.toml");
    ASSERT_TRUE(c) << c.error().message();
    EXPECT_EQ(c->camera.frameTimeout_ms, 100);
}

TEST(ConfigParseErrors, TruncatedString) {
    const std::string m =
        parseFailure("[camera]\nsource = \"replay\"\nreplay_dir = \"scenes/lit", ErrorCode::kParse);
    EXPECT_THAT(m, HasSubstr("pickline.toml:3: malformed TOML at column"));
    EXPECT_THAT(m, HasSubstr("truncated?"));
}

TEST(ConfigParseErrors, UnterminatedStringMidFile) {
    const std::string m =
        parseFailure("[camera]\nreplay_dir = \"scenes\nloop = true\n", ErrorCode::kParse);
    EXPECT_THAT(m, HasSubstr("pickline.toml:2: malformed TOML"));
    EXPECT_THAT(m, HasSubstr("unterminated string?"));
}

TEST(ConfigParseErrors, TruncatedTableHeader) {
    const std::string m = parseFailure("[camera]\nsource = \"replay\"\n[regist", ErrorCode::kParse);
    EXPECT_THAT(m, HasSubstr("pickline.toml:3: malformed TOML"));
    EXPECT_THAT(m, HasSubstr("truncated?"));
    const std::string h = parseFailure("[camera\nsource = \"replay\"\n", ErrorCode::kParse);
    EXPECT_THAT(h, HasSubstr("pickline.toml:1: malformed TOML"));
    EXPECT_THAT(h, HasSubstr("unterminated table header?"));
}

TEST(ConfigParseErrors, DuplicateKey) {
    const std::string m = parseFailure(
        "[camera]\n"
        "source = \"replay\"\n"
        "loop = true\n"
        "source = \"v4l2\"\n",
        ErrorCode::kParse);
    EXPECT_THAT(m, HasSubstr("pickline.toml:4: duplicate key camera.source (first at line 2); each "
                             "key may appear once"));
}

TEST(ConfigParseErrors, DuplicateSection) {
    const std::string m =
        parseFailure("[link]\nkind = \"can\"\n[link]\nkind = \"none\"\n", ErrorCode::kParse);
    EXPECT_THAT(m, HasSubstr("pickline.toml:3: duplicate section [link] (first at line 1); each "
                             "section may appear once"));
}

TEST(ConfigParseErrors, DuplicateKeyWithCommentsAndSpacing) {
    const std::string m = parseFailure(
        "[link]\nkind = \"can\"\n[gpio]  # wiring\n"
        "  chip=\"gpiochip0\"\nchip = \"gpiochip1\"\n",
        ErrorCode::kParse);
    EXPECT_THAT(m, HasSubstr("pickline.toml:5: duplicate key gpio.chip (first at line 4)"));
}

TEST(ConfigParseErrors, UnitWrittenInString) {
    const std::string m =
        parseFailure("[registration]\nmax_depth_mm = \"1.2 m\"\n", ErrorCode::kFormat);
    EXPECT_THAT(m, HasSubstr("pickline.toml:2: registration.max_depth_mm must be a plain number of "
                             "mm, not the string \"1.2 m\"; the unit is in the key's name: write "
                             "max_depth_mm = 1200"));
}

TEST(ConfigParseErrors, UnknownUnitInString) {
    const std::string m =
        parseFailure("[registration]\nmax_depth_mm = \"4 ft\"\n", ErrorCode::kFormat);
    EXPECT_THAT(m, HasSubstr("the unit is in the key's name (mm)"));
}

TEST(ConfigParseErrors, MetresForMillimetres) {
    const std::string m = parseFailure("[registration]\nmin_depth_mm = 0.55\nmax_depth_mm = 1.2\n",
                                       ErrorCode::kOutOfRange);
    // The first in the file is reported.
    EXPECT_THAT(m, HasSubstr("pickline.toml:2: registration.min_depth_mm = 0.55 looks like metres; "
                             "write 550 (mm)"));
    const std::string second =
        parseFailure("[registration]\nmin_depth_mm = 1.2\n", ErrorCode::kOutOfRange);
    EXPECT_THAT(second, HasSubstr("min_depth_mm = 1.2 looks like metres; write 1200 (mm)"));
}

TEST(ConfigParseErrors, SecondsForMilliseconds) {
    EXPECT_THAT(parseFailure("[camera]\nframe_timeout_ms = 2\n", ErrorCode::kOutOfRange),
                HasSubstr("pickline.toml:2: camera.frame_timeout_ms = 2 looks like seconds; write "
                          "2000 (ms)"));
    EXPECT_THAT(parseFailure("[camera]\nframe_timeout_ms = 0.5\n", ErrorCode::kOutOfRange),
                HasSubstr("frame_timeout_ms = 0.5 looks like seconds; write 500 (ms)"));
}

TEST(ConfigParseErrors, EnumValueNotInSet) {
    const std::string m = parseFailure("[camera]\nsource = \"usb\"\n", ErrorCode::kOutOfRange);
    EXPECT_THAT(m, HasSubstr("pickline.toml:2: camera.source must be one of replay, v4l2, "
                             "libcamera; got \"usb\""));
}

TEST(ConfigParseErrors, EnumValueNearMiss) {
    const std::string m = parseFailure("[pipeline]\nsegmenter = \"DNN\"\n", ErrorCode::kOutOfRange);
    EXPECT_THAT(m, HasSubstr("pipeline.segmenter must be one of truth, dnn, gmm; got \"DNN\" (did "
                             "you mean dnn?)"));
}

TEST(ConfigParseErrors, ProfileNotASnakeName) {
    const std::string m =
        parseFailure("[pipeline]\nprofile = \"Litchi Branch\"\n", ErrorCode::kFormat);
    EXPECT_THAT(m, HasSubstr("pickline.toml:2: pipeline.profile = \"Litchi Branch\" must be a "
                             "snake_case name"));
}

TEST(ConfigParseErrors, ControlCharacterInString) {
    const std::string m =
        parseFailure("[camera]\ndepth_device = \"/dev/vid\\u0000eo0\"\n", ErrorCode::kFormat);
    EXPECT_THAT(m, HasSubstr("pickline.toml:2: camera.depth_device contains a control character"));
}

TEST(ConfigParseErrors, NotANumber) {
    const std::string m =
        parseFailure("[registration]\nmax_depth_mm = nan\n", ErrorCode::kOutOfRange);
    EXPECT_THAT(m, HasSubstr("pickline.toml:2: registration.max_depth_mm must be a finite number"));
}

TEST(ConfigParseErrors, TooLarge) {
    std::string big = "[camera]\n";
    big.append(2u << 20, '#');
    EXPECT_THAT(parseFailure(big, ErrorCode::kFormat), HasSubstr("too large"));
}

TEST(ConfigParseErrors, FirstErrorInFileOrderWins) {
    // Tables iterate alphabetically inside toml++; the report follows the file instead.
    const std::string m = parseFailure(
        "[trigger]\nmode = \"sometimes\"\n"
        "[camera]\nsource = \"usb\"\n",
        ErrorCode::kOutOfRange);
    EXPECT_THAT(m, HasSubstr("pickline.toml:2: trigger.mode"));
}

}  // namespace
}  // namespace pickline
