// Synthetic label maps with realistic twig content for tests and benchmarks: curved twigs about
// 3 px wide with short side branches, fruit blobs at most twig ends, a few fruitless twigs and
// pixel holes. Deterministic for a seed on every machine (pickline::Random, arithmetic and sqrt).
#pragma once

#include <cstdint>

#include "tests/algorithms/skeleton/test_image.hpp"

namespace pickline::test {

struct TwigSceneParams {
    int width = 512;
    int height = 424;
    int twigs = 8;
    int fruitlessTwigs = 2;   // of which carry no fruit
    int sideBranches = 3;     // per twig
    double twigRadius_px = 1.2;  // 3 px wide
    double holeFraction = 0.02;  // twig pixels knocked out to background
    std::uint64_t seed = 1;
};

// Labels 0 background, 1 fruit, 2 twig.
TestImage makeTwigScene(const TwigSceneParams& params);

// Random binary mask: each pixel foreground with probability `density`, then `grow` rounds where a
// pixel becomes foreground if any 4-neighbour is (blobby shapes with holes).
TestImage makeRandomMask(int width, int height, double density, int grow, std::uint64_t seed);

// FNV-1a over the pixels: the hash the tests pin masks with.
std::uint64_t fnv1a(const TestImage& image);

}  // namespace pickline::test
