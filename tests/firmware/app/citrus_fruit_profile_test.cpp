// The citrus_fruit profile in the firmware's frame loop on the committed D435i citrus scene, with
// the GMM-Bayes segmenter and the SVM from models/: targets every frame, and no heap allocation
// over 300 frames after warm-up (capture, segmentation, pipeline, targets line and console).
#include <fcntl.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "algorithms/segmentation/gmm/gmm_segmenter.hpp"
#include "drivers/replay/replay_source.hpp"
#include "firmware/app/frame_loop.hpp"
#include "firmware/app/profiles/citrus_fruit_profile.hpp"
#include "tests/support/alloc_guard.hpp"
#include "tests/support/files.hpp"

namespace pickline {
namespace {

using ::pickline::test::sourcePath;

TEST(CitrusFruitProfile, FrameLoopOnTheCitrusSceneAllocatesNothingOver300Frames) {
    std::ifstream in(sourcePath("models/gmm/citrus.gmm"), std::ios::binary);
    const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    auto model = segmentation::parseGmmModel(text, "citrus.gmm");
    ASSERT_TRUE(model) << model.error().message();
    auto gmm = segmentation::GmmSegmenter::create(*model, {});
    ASSERT_TRUE(gmm);

    CitrusFruitSettings settings;
    settings.svmPath = sourcePath("models/citrus/citrus-svm.txt");
    CitrusFruitProfile profile(settings);
    Config config;
    ReplayOptions ro;
    ro.loop = true;
    ro.maxPngBytes = config.limits.maxPngBytes;
    auto source = ReplaySource::open(sourcePath("scenes/citrus-d435i"), ro);
    ASSERT_TRUE(source) << source.error().message();
    FrameLoopOptions options;
    options.segmenter = SegmenterKind::kGmm;
    options.segmenterImpl = &*gmm;
    options.dropWhenFull = false;
    const int devNull = ::open("/dev/null", O_WRONLY);
    options.targetsFd = devNull;
    options.consoleFd = devNull;
    options.reportEvery = 10;
    FrameLoop loop;
    Arena sizing = Arena::sizing();
    auto c = loop.configure(config, options, **source, profile, sizing);
    ASSERT_TRUE(c) << c.error().message();
    auto arena = Arena::create(sizing.used());
    ASSERT_TRUE(arena);
    c = loop.configure(config, options, **source, profile, *arena);
    ASSERT_TRUE(c) << c.error().message();
    arena->freeze();

    int processed = 0;
    auto runFrames = [&](int n) {
        for (int guard = 0; processed < n && guard < 100000; ++guard) {
            loop.captureStep(1000);
            while (loop.processStep()) ++processed;
        }
    };
#if PICKLINE_UNDER_EMULATOR
    constexpr int kFrames = 20;  // qemu-user runs the same path, only slower
#else
    constexpr int kFrames = 300;
#endif
    runFrames(10);  // warm-up: every frame of the scene once
    ASSERT_GE(processed, 10);
    EXPECT_GT(profile.report().fruits, 0u) << "the scene's last frame has fruit";
    test::AllocationGuard guard;
    runFrames(10 + kFrames);
    const auto counts = guard.counts();
    ::close(devNull);
    EXPECT_GE(processed, 10 + kFrames);
    EXPECT_EQ(counts.total(), 0u) << "malloc " << counts.malloc << " new " << counts.operatorNew;
    EXPECT_EQ(loop.counts().errors, 0u);
}

}  // namespace
}  // namespace pickline
