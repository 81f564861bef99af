// The benchmark workloads (issue figures quote them by name): deterministic from a seed, the same
// on x86 and aarch64, and written to files so that every peer (scikit-learn, Open3D, PCL,
// scikit-image, OpenCV contrib) times exactly the same input.
//
//   twig clouds   skeleton points of fruit-bearing twigs: polylines 550-1200 mm away, a point
//                 every ~1.6 mm with 0.4 mm noise, the paper's ~800-point image up to 50 000
//   twig masks    twig pixels of a label map (random thick curves), Kinect 512x424, colour 1920x1080
//   fruit clouds  visible hemispheres of 30-45 mm fruits, points ~2 mm apart, gaps wider than the
//                 4 mm Euclidean tolerance between fruits (guava paper Sec. 2.2.2)
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace pickline::bench {

struct Cloud {
    std::vector<float> x, y, z;  // mm, camera frame
    std::size_t size() const noexcept { return x.size(); }
};

struct Mask {
    int width = 0;
    int height = 0;
    std::vector<std::uint8_t> pixels;  // 0 / 255
};

// DBSCAN parameters of the twig workloads: one twig's points chain at ~1.6 mm, twigs lie farther
// apart than eps. min_samples counts the point itself, as scikit-learn does.
inline constexpr float kTwigEps_mm = 6.0f;
inline constexpr std::uint32_t kTwigMinSamples = 4;
inline constexpr float kFruitTolerance_mm = 4.0f;  // guava paper Sec. 2.2.2

Cloud twigCloud(std::size_t points, std::uint64_t seed);
Cloud fruitCloud(std::size_t points, std::uint64_t seed);
Mask twigMask(int width, int height, std::uint64_t seed);

struct WorkloadSpec {
    const char* name;   // file stem: twig_800, mask_1920x1080, fruit_50000
    enum Kind : std::uint8_t { kTwig, kMask, kFruit } kind;
    std::size_t points; // clouds
    int width, height;  // masks
};

// Every workload of the peer comparison, in table order.
const std::vector<WorkloadSpec>& workloadSpecs();
inline constexpr std::uint64_t kWorkloadSeed = 20240601;

}  // namespace pickline::bench
