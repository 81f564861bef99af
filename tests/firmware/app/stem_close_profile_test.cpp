// The stem_close profile on its own: registered, its [stem_close] section, a synthetic close-view
// frame (label map and depth) to its one picking line, the not-found summary, zero allocations.
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "firmware/app/profile_registry.hpp"
#include "firmware/app/profiles/stem_close_profile.hpp"
#include "tests/algorithms/pipelines/stem_close_scene.hpp"
#include "tests/support/alloc_guard.hpp"
#include "tests/support/files.hpp"

namespace pickline {
namespace {

using ::testing::HasSubstr;

Calibration calibrationOf(const test::CloseScene& scene) {
    Calibration c;
    c.colour = scene.colour;
    c.depth = scene.depth;
    c.colourFromDepth = scene.colourFromDepth;
    return c;
}

struct StemCloseRun {
    Arena arena;
    FrameTargets targets;
};

std::unique_ptr<StemCloseRun> configuredRun(StemCloseProfile& profile,
                                            const Calibration& calibration) {
    Config config;
    Arena sizing = Arena::sizing();
    const Status s = profile.configure(config, calibration, sizing);
    EXPECT_TRUE(s.has_value()) << s.error().message();
    auto run = std::make_unique<StemCloseRun>(
        StemCloseRun{std::move(*Arena::create(sizing.used() + (1 << 16))), {}});
    EXPECT_TRUE(profile.configure(config, calibration, run->arena).has_value());
    EXPECT_TRUE(run->targets.lines.configure(4, run->arena, "targets.lines").has_value());
    return run;
}

TEST(StemCloseProfile, IsRegisteredNeedsLabelsAndHasTheSectionsDefaults) {
    const ProfileEntry* e = findProfile("stem_close");
    ASSERT_NE(e, nullptr);
    auto p = e->make(ProfileSettings{});
    EXPECT_TRUE(p->needsLabels());
    EXPECT_EQ(p->outputs(), kTargetLines);
    // The section's defaults are the pipeline's and the instance source's.
    const pipelines::StemCloseParams fromSection = stemCloseParams(StemCloseSettings{});
    const pipelines::StemCloseParams defaults;
    EXPECT_EQ(fromSection.registration.minDepth_mm, defaults.registration.minDepth_mm);
    EXPECT_EQ(fromSection.registration.maxDepth_mm, defaults.registration.maxDepth_mm);
    EXPECT_EQ(fromSection.grid.scale, defaults.grid.scale);
    EXPECT_EQ(fromSection.centreRule, defaults.centreRule);
    EXPECT_EQ(fromSection.stemMask.minPixels, defaults.stemMask.minPixels);
    EXPECT_EQ(fromSection.maxStemWidth_px, defaults.maxStemWidth_px);
    EXPECT_EQ(fromSection.maxStemHeight_px, defaults.maxStemHeight_px);
    EXPECT_EQ(fromSection.line.burrs.maxSpurLength, defaults.line.burrs.maxSpurLength);
    EXPECT_EQ(fromSection.line.prune, defaults.line.prune);
    EXPECT_EQ(fromSection.line.minSupport, defaults.line.minSupport);
    EXPECT_EQ(fromSection.referenceWindow, defaults.referenceWindow);
    EXPECT_EQ(fromSection.minDepthSamples, defaults.minDepthSamples);
    EXPECT_EQ(fromSection.referenceBand_mm, defaults.referenceBand_mm);
    EXPECT_EQ(fromSection.stemTilt, defaults.stemTilt);
    EXPECT_EQ(fromSection.maxLean, defaults.maxLean);
    const segmentation::LabelInstancesParams inst = stemCloseInstanceParams(StemCloseSettings{});
    const segmentation::LabelInstancesParams instDefaults;
    EXPECT_EQ(inst.minBunchArea, instDefaults.minBunchArea);
    EXPECT_EQ(inst.minForkArea, instDefaults.minForkArea);
    EXPECT_EQ(inst.maxBunches, instDefaults.maxBunches);
    EXPECT_EQ(inst.maxForks, instDefaults.maxForks);
    EXPECT_STREQ(stemCloseSection().name, "stem_close");
}

TEST(StemCloseProfile, TheHostReplayConfigurationSelectsItWithItsSection) {
    ProfileSettings settings;
    settings.stemClose.minDepth_mm = 1.0;  // overwritten by the file
    const std::vector<SectionBinding> sections = bindProfileSections(settings);
    auto config =
        loadConfig(test::sourcePath("board/host-replay/stem-close.toml").c_str(), sections);
    ASSERT_TRUE(config.has_value()) << config.error().message();
    EXPECT_EQ(config->pipeline.profile, "stem_close");
    EXPECT_EQ(settings.stemClose.minDepth_mm, 60.0);
    EXPECT_EQ(settings.stemClose.maxDepth_mm, 600.0);
    EXPECT_EQ(settings.stemClose.centreRule, pipelines::CentreRule::kCentreLine);
}

TEST(StemCloseProfile, GivesTheStemLineOfASyntheticFrameAndSaysWhyWhenThereIsNone) {
    test::CloseScene scene = test::CloseScene::make(320, 240, 300.0);
    scene.bunch(160, 10, 100, 5, 10, 40);
    scene.render(150.0, 450);
    StemCloseProfile profile{StemCloseSettings{}};
    auto run = configuredRun(profile, calibrationOf(scene));
    EXPECT_THAT(profile.details(), HasSubstr("vertical centre line"));
    EXPECT_THAT(profile.details(), HasSubstr("60-600 mm"));

    std::vector<Rgb8> colour(320 * 240, Rgb8{90, 140, 50});
    RgbdFrame frame;
    frame.colour = ColourView::packed(colour.data(), 320, 240);
    frame.depth = DepthView::packed(scene.depthImage.data(), scene.depthWidth, scene.depthHeight);
    StageTimer timer;
    run->targets.clear();
    const Status ok = profile.process(frame, scene.labelView(), run->targets, timer);
    ASSERT_TRUE(ok.has_value()) << ok.error().message();
    ASSERT_EQ(run->targets.lines.size(), 1u);
    const PickingLine& line = run->targets.lines[0];
    const Eigen::Vector3d top = scene.pointAt(160.0, 10.0, 150.0);
    EXPECT_LT((line.pickingPoint_mm.cast<double>() - top).norm(), 1.8);
    EXPECT_EQ(line.p1_mm, line.pickingPoint_mm);
    EXPECT_LT(line.direction.y(), -0.999f);  // p0 -> p1 upwards
    EXPECT_THAT(std::string(run->targets.summary), HasSubstr("stem line"));

    // Zero allocations per frame after the first.
    test::AllocationGuard guard;
    for (int i = 0; i < 300; ++i) {
        run->targets.clear();
        timer.reset();
        ASSERT_TRUE(profile.process(frame, scene.labelView(), run->targets, timer).has_value());
    }
    EXPECT_EQ(guard.total(), 0u);

    // A frame without bunches: no line, the reason in the summary, not an error.
    std::vector<std::uint8_t> nothing(320 * 240, kLabelBackground);
    run->targets.clear();
    const Status none = profile.process(frame, ConstLabelView::packed(nothing.data(), 320, 240),
                                        run->targets, timer);
    ASSERT_TRUE(none.has_value());
    EXPECT_EQ(run->targets.lines.size(), 0u);
    EXPECT_THAT(std::string(run->targets.summary), HasSubstr("no stem line: no bunch"));

    // No label map: an error naming what it needs.
    const Status noLabels = profile.process(frame, ConstLabelView{}, run->targets, timer);
    ASSERT_FALSE(noLabels.has_value());
    EXPECT_THAT(noLabels.error().message(), HasSubstr("stem_close needs a label map"));
}

}  // namespace
}  // namespace pickline
