// The bit-plane kernel of ZhangSuenThinning (Kernel::kVector) against its scalar reference
// (Kernel::kScalar): identical skeletons and statistics on random and generated masks, across
// the 64-pixel word boundaries, through strided views and with any non-zero foreground value.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "algorithms/core/random.hpp"
#include "algorithms/skeleton/zhang_suen.hpp"
#include "tests/algorithms/skeleton/stage_fixture.hpp"
#include "tests/algorithms/skeleton/synthetic_twigs.hpp"
#include "tests/algorithms/skeleton/test_image.hpp"

namespace pickline::skeleton {
namespace {

using test::TestImage;

ZhangSuenParams withKernel(Kernel kernel, int maxIterations = 0) {
    ZhangSuenParams params;
    params.kernel = kernel;
    params.maxIterations = maxIterations;
    return params;
}

struct Pair {
    test::Configured<ZhangSuenThinning> vector;
    test::Configured<ZhangSuenThinning> scalar;
};

Pair makePair(int maxWidth, int maxHeight, int maxIterations = 0) {
    return {test::configureStage<ZhangSuenThinning>(withKernel(Kernel::kVector, maxIterations),
                                                    maxWidth, maxHeight),
            test::configureStage<ZhangSuenThinning>(withKernel(Kernel::kScalar, maxIterations),
                                                    maxWidth, maxHeight)};
}

TestImage thin(ZhangSuenThinning& stage, const TestImage& in) {
    TestImage out(in.width, in.height);
    auto status = stage.process(in.view(), out.view());
    EXPECT_TRUE(status.has_value()) << (status ? "" : status.error().message());
    return out;
}

// Thins with both kernels; expects the same pixels and statistics. Returns the skeleton.
TestImage expectSame(Pair& pair, const TestImage& mask, const char* what) {
    const TestImage a = thin(pair.vector.stage, mask);
    const TestImage b = thin(pair.scalar.stage, mask);
    EXPECT_EQ(a, b) << what << " " << mask.width << "x" << mask.height;
    const ZhangSuenStats& sa = pair.vector.stage.stats();
    const ZhangSuenStats& sb = pair.scalar.stage.stats();
    EXPECT_EQ(sa.subIterations, sb.subIterations) << what;
    EXPECT_EQ(sa.deleted, sb.deleted) << what;
    EXPECT_EQ(sa.converged, sb.converged) << what;
    return a;
}

// Random thick curves, the shape of the benchmark workloads, drawn as discs along a random walk.
TestImage thickCurves(int width, int height, int curves, std::uint64_t seed) {
    Random rng(seed);
    TestImage mask(width, height);
    for (int k = 0; k < curves; ++k) {
        double x = rng.uniform(0.0, width);
        double y = rng.uniform(0.0, height);
        double heading = rng.uniform(0.0, 6.283185307179586);
        const int radius = static_cast<int>(rng.below(9));
        const int steps = 20 + static_cast<int>(rng.below(200));
        for (int s = 0; s < steps; ++s) {
            heading += 0.15 * rng.normalish();
            x += 2.0 * std::cos(heading);
            y += 2.0 * std::sin(heading);
            for (int dy = -radius; dy <= radius; ++dy) {
                for (int dx = -radius; dx <= radius; ++dx) {
                    const int px = static_cast<int>(x) + dx;
                    const int py = static_cast<int>(y) + dy;
                    if (dx * dx + dy * dy > radius * radius + radius) continue;
                    if (px < 0 || py < 0 || px >= width || py >= height) continue;
                    mask.at(px, py) = 255;
                }
            }
        }
    }
    return mask;
}

TEST(ZhangSuenBitplane, EqualsScalarAcrossWordBoundaries) {
    auto pair = makePair(260, 48);
    int thinned = 0;
    std::uint64_t seed = 1;
    for (const int w : {1, 2, 7, 8, 9, 15, 63, 64, 65, 127, 128, 129, 191, 192, 193, 255, 260}) {
        for (int round = 0; round < 12; ++round, ++seed) {
            const double density = 0.05 + 0.7 * static_cast<double>(seed % 9) / 9.0;
            const int grow = static_cast<int>(seed % 4);
            const int h = 1 + static_cast<int>(seed * 13 % 48);
            const TestImage mask = test::makeRandomMask(w, h, density, grow, seed);
            const TestImage out = expectSame(pair, mask, "random");
            if (HasFailure()) return;
            thinned += out != mask ? 1 : 0;
        }
    }
    EXPECT_GT(thinned, 150);  // most of the 204 masks were actually thinned
}

TEST(ZhangSuenBitplane, EqualsScalarOnTwigScenesAndThickCurves) {
    for (const auto& [w, h] : {std::pair{512, 424}, std::pair{848, 480}, std::pair{1920, 1080}}) {
        auto pair = makePair(w, h);
        for (std::uint64_t seed = 1; seed <= 3; ++seed) {
            test::TwigSceneParams params;
            params.width = w;
            params.height = h;
            params.seed = seed;
            // Labels 1 and 2 (fruit blobs and twigs) are both foreground: non-0/1 values.
            const TestImage scene = test::makeTwigScene(params);
            const TestImage a = expectSame(pair, scene, "twig scene");
            EXPECT_LT(test::foregroundCount(a), test::foregroundCount(scene) / 2);
            const TestImage curves = thickCurves(w, h, 40, seed);
            const TestImage b = expectSame(pair, curves, "thick curves");
            EXPECT_LT(test::foregroundCount(b), test::foregroundCount(curves) / 2);
        }
    }
}

TEST(ZhangSuenBitplane, EqualsScalarUnderTheIterationLimit) {
    const TestImage mask = thickCurves(200, 150, 12, 7);
    for (int limit = 1; limit <= 6; ++limit) {
        auto pair = makePair(200, 150, limit);
        expectSame(pair, mask, "limited");
        EXPECT_EQ(pair.vector.stage.stats().subIterations, 2 * limit);
        EXPECT_FALSE(pair.vector.stage.stats().converged);
    }
}

TEST(ZhangSuenBitplane, ReadsAnyForegroundValueThroughStridedViews) {
    // Every byte value as foreground, rows padded with non-zero junk the stage must not read.
    constexpr int kW = 131, kH = 37, kStride = 160;
    const TestImage shape = thickCurves(kW, kH, 6, 3);
    std::vector<std::uint8_t> memory(static_cast<std::size_t>(kStride) * kH, 0xA5);
    TestImage binary(kW, kH);
    int v = 0;
    for (int y = 0; y < kH; ++y) {
        for (int x = 0; x < kW; ++x) {
            const bool on = shape.at(x, y) != 0;
            memory[static_cast<std::size_t>(y) * kStride + static_cast<std::size_t>(x)] =
                static_cast<std::uint8_t>(on ? 1 + (v++ % 255) : 0);
            binary.at(x, y) = on ? 1 : 0;
        }
    }
    auto view = ConstLabelView::wrap(memory.data(), kW, kH, kStride, memory.size());
    ASSERT_TRUE(view.has_value());
    auto pair = makePair(kW, kH);
    TestImage fromStrided(kW, kH);
    ASSERT_TRUE(pair.vector.stage.process(*view, fromStrided.view()).has_value());
    EXPECT_EQ(fromStrided, thin(pair.scalar.stage, binary));
}

TEST(ZhangSuenBitplane, BothKernelsRejectMasksBeyondCapacity) {
    auto pair = makePair(20, 10);
    TestImage big(21, 10), out(21, 10);
    for (auto* stage : {&pair.vector.stage, &pair.scalar.stage}) {
        auto status = stage->process(big.view(), out.view());
        ASSERT_FALSE(status.has_value());
        EXPECT_EQ(status.error().code(), ErrorCode::kCapacity);
    }
}

}  // namespace
}  // namespace pickline::skeleton
