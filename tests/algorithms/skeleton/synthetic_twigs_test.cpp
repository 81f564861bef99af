#include "tests/algorithms/skeleton/synthetic_twigs.hpp"

#include <gtest/gtest.h>

#include <cstdio>

namespace pickline::test {
namespace {

// The scenes feed every cross-machine comparison, so they must be bit-identical everywhere.
TEST(TwigScene, IsTheSameOnEveryMachine) {
    const TestImage scene = makeTwigScene(TwigSceneParams{});
    int counts[3] = {0, 0, 0};
    for (const std::uint8_t v : scene.pixels) ++counts[v];
    std::printf("scene: %d background, %d fruit, %d twig, hash %016llx\n", counts[0], counts[1], counts[2],
                static_cast<unsigned long long>(fnv1a(scene)));
    EXPECT_EQ(fnv1a(scene), 0xafe22b0e05f11eefULL);
}

}  // namespace
}  // namespace pickline::test
