// A params struct from outside firmware/config bound to a section of its own, as a crop pipeline
// does.
#include <cstdint>
#include <string>

#include "firmware/config/config_schema.hpp"
#include "tests/firmware/config/config_test_util.hpp"

namespace pickline {
namespace {

using ::testing::HasSubstr;

struct BranchParams {
    double epsScale = 1.5;
    int minPoints = 8;
    bool pruneBurrs = true;
    std::string kernel = "zhang_suen";
};

struct OtherParams {
    int x = 0;
};

constexpr KeySpec kBranchKeys[] = {
    numberKey<&BranchParams::epsScale>("eps_scale", 0.1, 10.0, "", "DBSCAN radius scale", "test"),
    numberKey<&BranchParams::minPoints>("min_points", 1, 1000, "points", "DBSCAN core points",
                                        "test"),
    boolKey<&BranchParams::pruneBurrs>("prune_burrs", "remove skeleton burrs", "test"),
    nameKey<&BranchParams::kernel>("kernel", "thinning kernel", "test"),
};
constexpr SectionSpec kBranchSection =
    sectionOf<BranchParams>("litchi_branch", "Fruit-bearing branches", kBranchKeys);

Expected<Config> parseWith(std::string_view text, std::span<const SectionBinding> sections) {
    ParseOptions options;
    options.sections = sections;
    return parseConfig(text, "pickline.toml", options);
}

TEST(SectionBinding, FillsTheBoundStruct) {
    BranchParams params;
    const SectionBinding extra[] = {bindSection(kBranchSection, params)};
    const auto c = parseWith(
        "[camera]\nsource = \"v4l2\"\n"
        "[litchi_branch]\neps_scale = 2.25\nmin_points = 12\n"
        "prune_burrs = false\n",
        extra);
    ASSERT_TRUE(c.has_value()) << c.error().message();
    EXPECT_EQ(params.epsScale, 2.25);
    EXPECT_EQ(params.minPoints, 12);
    EXPECT_FALSE(params.pruneBurrs);
    EXPECT_EQ(params.kernel, "zhang_suen");
    EXPECT_STREQ(originOf(*c, "litchi_branch.min_points"), "pickline.toml:5");
}

TEST(SectionBinding, SameChecksAsBuiltins) {
    BranchParams params;
    const SectionBinding extra[] = {bindSection(kBranchSection, params)};
    const auto typo = parseWith("[litchi_branch]\nmin_point = 3\n", extra);
    ASSERT_FALSE(typo.has_value());
    EXPECT_THAT(typo.error().message(),
                HasSubstr("pickline.toml:2: unknown key litchi_branch.min_point; did you mean "
                          "min_points?"));
    const auto range = parseWith("[litchi_branch]\neps_scale = 20\n", extra);
    ASSERT_FALSE(range.has_value());
    EXPECT_THAT(range.error().message(),
                HasSubstr("litchi_branch.eps_scale = 20 is out of range [0.1, 10]"));
}

TEST(SectionBinding, UnboundSectionIsUnknown) {
    const auto c = parseConfig("[litchi_branch]\nmin_points = 3\n", "pickline.toml");
    ASSERT_FALSE(c.has_value());
    EXPECT_THAT(c.error().message(), HasSubstr("unknown section [litchi_branch]"));
}

TEST(SectionBinding, WrongObjectTypeIsRefused) {
    OtherParams other;
    const SectionBinding extra[] = {
        {&kBranchSection, &other, bindSection(kBranchSection, other).ownerTag}};
    const auto c = parseWith("[camera]\n", extra);
    ASSERT_FALSE(c.has_value());
    EXPECT_EQ(c.error().code(), ErrorCode::kInternal);
}

TEST(SectionBinding, NameClashWithABuiltinIsRefused) {
    BranchParams params;
    static constexpr SectionSpec kClash = sectionOf<BranchParams>("camera", "clash", kBranchKeys);
    const SectionBinding extra[] = {bindSection(kClash, params)};
    const auto c = parseWith("[camera]\n", extra);
    ASSERT_FALSE(c.has_value());
    EXPECT_EQ(c.error().code(), ErrorCode::kInternal);
    EXPECT_THAT(c.error().message(), HasSubstr("[camera] is bound twice"));
}

TEST(SectionBinding, DescribedAndDocumented) {
    BranchParams params;
    params.minPoints = 9;
    const SectionBinding extra[] = {bindSection(kBranchSection, params)};
    const std::string text = describeConfig(Config{}, extra);
    EXPECT_THAT(text, HasSubstr("\nlitchi_branch.eps_scale = 1.5\nlitchi_branch.min_points = 9\n"));
    const SectionSpec* sections[] = {&kBranchSection};
    const std::string ref = schemaReference(sections);
    EXPECT_THAT(ref, HasSubstr("### [litchi_branch]"));
    EXPECT_THAT(ref, HasSubstr("| `min_points` | integer | `8` | 1 to 1000 | points |"));
}

TEST(SectionBinding, CheckSectionFindsADefaultOutsideItsRange) {
    static constexpr KeySpec kBad[] = {
        numberKey<&BranchParams::minPoints>("min_points", 10, 20, "", "core points", "test"),
    };
    static constexpr SectionSpec kBadSection = sectionOf<BranchParams>("bad", "Bad", kBad);
    const Status s = checkSection(kBadSection);
    ASSERT_FALSE(s.has_value());
    EXPECT_EQ(s.error().code(), ErrorCode::kInternal);
    EXPECT_THAT(s.error().message(), HasSubstr("bad.min_points: default 8 is outside"));
}

TEST(SectionBinding, CheckSectionFindsARangeWiderThanTheField) {
    struct Narrow {
        std::uint8_t level = 3;
    };
    static constexpr KeySpec kWide[] = {
        numberKey<&Narrow::level>("level", 0, 1000, "", "does not fit in 8 bits", "test"),
    };
    static constexpr SectionSpec kWideSection = sectionOf<Narrow>("wide", "Wide", kWide);
    const Status s = checkSection(kWideSection);
    ASSERT_FALSE(s.has_value());
    EXPECT_THAT(s.error().message(), HasSubstr("wide.level is malformed"));
}

TEST(SectionBinding, CheckSectionFindsADuplicateKey) {
    static constexpr KeySpec kTwice[] = {
        boolKey<&BranchParams::pruneBurrs>("prune", "a", "test"),
        boolKey<&BranchParams::pruneBurrs>("prune", "b", "test"),
    };
    static constexpr SectionSpec kTwiceSection = sectionOf<BranchParams>("twice", "Twice", kTwice);
    const Status s = checkSection(kTwiceSection);
    ASSERT_FALSE(s.has_value());
    EXPECT_THAT(s.error().message(), HasSubstr("twice.prune is declared twice"));
}

}  // namespace
}  // namespace pickline
