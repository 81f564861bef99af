// The [litchi_branch] section: every key reaches the pipeline's parameters, the defaults are the
// pipeline's own, and out-of-range values are refused at start-up.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "firmware/app/profiles/litchi_branch_settings.hpp"

namespace pickline {
namespace {

using ::testing::HasSubstr;

Expected<Config> parseLitchi(std::string_view text, LitchiBranchSettings& settings) {
    const SectionBinding sections[] = {bindSection(litchiBranchSection(), settings)};
    ParseOptions options;
    options.sections = sections;
    return parseConfig(text, "pickline.toml", options);
}

TEST(LitchiBranchSettings, DefaultsAreThePipelineDefaults) {
    LitchiBranchSettings settings;
    const auto config = parseLitchi("[litchi_branch]\n", settings);
    ASSERT_TRUE(config.has_value()) << config.error().message();
    const pipelines::LitchiBranchParams p = litchiBranchParams(*config, settings);
    const pipelines::LitchiBranchParams reference;
    EXPECT_EQ(p.grid.scale, reference.grid.scale);
    EXPECT_EQ(p.thickBranches.coreHalfWidth_mm, reference.thickBranches.coreHalfWidth_mm);
    EXPECT_EQ(p.pointsAlongTwig, reference.pointsAlongTwig);
    EXPECT_EQ(p.skeletonPoints.spacing_mm, reference.skeletonPoints.spacing_mm);
    EXPECT_EQ(p.skeletonPoints.outlier_mm, reference.skeletonPoints.outlier_mm);
    EXPECT_EQ(p.skeletonPoints.minPathLength_mm, reference.skeletonPoints.minPathLength_mm);
    EXPECT_EQ(p.skeletonPoints.fruitRadius, reference.skeletonPoints.fruitRadius);
    EXPECT_EQ(p.acceptance.minContribution, reference.acceptance.minContribution);
    EXPECT_EQ(p.acceptance.minLength_mm, reference.acceptance.minLength_mm);
    EXPECT_EQ(p.acceptance.maxLength_mm, reference.acceptance.maxLength_mm);
    EXPECT_EQ(p.acceptance.fruitRadius_mm, reference.acceptance.fruitRadius_mm);
    EXPECT_EQ(p.acceptance.minFruitSamples, reference.acceptance.minFruitSamples);
}

TEST(LitchiBranchSettings, EveryLineAcceptanceKeyReachesTheParameters) {
    LitchiBranchSettings settings;
    const auto config = parseLitchi(
        "[litchi_branch]\n"
        "min_line_contribution = 0.8\n"
        "min_line_length_mm = 25\n"
        "max_line_length_mm = 300\n"
        "fruit_at_lower_end_mm = 0\n"
        "min_fruit_samples = 4\n",
        settings);
    ASSERT_TRUE(config.has_value()) << config.error().message();
    const pipelines::LitchiBranchParams p = litchiBranchParams(*config, settings);
    EXPECT_FLOAT_EQ(p.acceptance.minContribution, 0.8f);
    EXPECT_FLOAT_EQ(p.acceptance.minLength_mm, 25.0f);
    EXPECT_FLOAT_EQ(p.acceptance.maxLength_mm, 300.0f);
    EXPECT_EQ(p.acceptance.fruitRadius_mm, 0.0f);
    EXPECT_EQ(p.acceptance.minFruitSamples, 4);
    const auto ratio = parseLitchi("[litchi_branch]\nmin_line_contribution = 1.5\n", settings);
    ASSERT_FALSE(ratio.has_value());
    EXPECT_THAT(ratio.error().message(), HasSubstr("litchi_branch.min_line_contribution = 1.5"));
    const auto radius = parseLitchi("[litchi_branch]\nfruit_at_lower_end_mm = -5\n", settings);
    ASSERT_FALSE(radius.has_value());
    EXPECT_THAT(radius.error().message(), HasSubstr("litchi_branch.fruit_at_lower_end_mm = -5"));
}

TEST(LitchiBranchSettings, EveryColourGridKeyReachesTheParameters) {
    LitchiBranchSettings settings;
    const auto config = parseLitchi(
        "[litchi_branch]\n"
        "grid_scale = 3\n"
        "thick_core_half_width_mm = 6.5\n"
        "points_along_twig = false\n"
        "point_spacing_mm = 1.5\n"
        "depth_outlier_mm = 20\n"
        "min_path_length_mm = 40\n"
        "fruit_seed_radius_cells = 0\n",
        settings);
    ASSERT_TRUE(config.has_value()) << config.error().message();
    const pipelines::LitchiBranchParams p = litchiBranchParams(*config, settings);
    EXPECT_EQ(p.grid.scale, 3);
    EXPECT_FLOAT_EQ(p.thickBranches.coreHalfWidth_mm, 6.5f);
    EXPECT_FALSE(p.pointsAlongTwig);
    EXPECT_FLOAT_EQ(p.skeletonPoints.spacing_mm, 1.5f);
    EXPECT_FLOAT_EQ(p.skeletonPoints.outlier_mm, 20.0f);
    EXPECT_FLOAT_EQ(p.skeletonPoints.minPathLength_mm, 40.0f);
    EXPECT_EQ(p.skeletonPoints.fruitRadius, 0);
}

TEST(LitchiBranchSettings, OutOfRangeValuesAreRefused) {
    LitchiBranchSettings settings;
    const auto scale = parseLitchi("[litchi_branch]\ngrid_scale = 0\n", settings);
    ASSERT_FALSE(scale.has_value());
    EXPECT_THAT(scale.error().message(), HasSubstr("litchi_branch.grid_scale = 0 px is out of range [1, 8]"));
    const auto radius = parseLitchi("[litchi_branch]\nfruit_seed_radius_cells = 7\n", settings);
    ASSERT_FALSE(radius.has_value());
    EXPECT_THAT(radius.error().message(), HasSubstr("litchi_branch.fruit_seed_radius_cells = 7"));
}

}  // namespace
}  // namespace pickline
