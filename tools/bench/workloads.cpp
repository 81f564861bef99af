#include "tools/bench/workloads.hpp"

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "algorithms/core/random.hpp"

namespace pickline::bench {

namespace {

constexpr double kPi = 3.14159265358979323846;

void push(Cloud& c, double x, double y, double z) {
    c.x.push_back(static_cast<float>(x));
    c.y.push_back(static_cast<float>(y));
    c.z.push_back(static_cast<float>(z));
}

}  // namespace

Cloud twigCloud(std::size_t points, std::uint64_t seed) {
    Random rng(seed);
    Cloud c;
    c.x.reserve(points);
    c.y.reserve(points);
    c.z.reserve(points);
    // Twigs of ~250 points (~400 mm) each, spread over a volume that grows with the count so the
    // density of twigs stays that of one canopy view.
    const std::size_t twigs = points / 250 + 1;
    const double side = 300.0 * std::cbrt(static_cast<double>(twigs));
    std::size_t made = 0;
    for (std::size_t t = 0; t < twigs && made < points; ++t) {
        double px = rng.uniform(-side, side);
        double py = rng.uniform(-side, side);
        double pz = rng.uniform(550.0, 550.0 + 2.0 * side);
        double heading = rng.uniform(0.0, 2.0 * kPi);
        double pitch = rng.uniform(-0.6, 0.6);
        const std::size_t n = t + 1 == twigs ? points - made : std::min<std::size_t>(250, points - made);
        for (std::size_t i = 0; i < n; ++i) {
            heading += 0.02 * rng.normalish();
            pitch += 0.01 * rng.normalish();
            px += 1.6 * std::cos(pitch) * std::cos(heading);
            py += 1.6 * std::cos(pitch) * std::sin(heading);
            pz += 1.6 * std::sin(pitch);
            push(c, px + 0.4 * rng.normalish(), py + 0.4 * rng.normalish(), pz + 0.4 * rng.normalish());
        }
        made += n;
    }
    return c;
}

Cloud fruitCloud(std::size_t points, std::uint64_t seed) {
    Random rng(seed);
    Cloud c;
    c.x.reserve(points);
    c.y.reserve(points);
    c.z.reserve(points);
    const std::size_t perFruit = 1000;
    const std::size_t fruits = (points + perFruit - 1) / perFruit;
    // Fruit centres on a jittered grid 110 mm apart: with radii below 45 mm the surfaces of two
    // fruits stay more than the tolerance apart.
    const auto perRow = static_cast<std::size_t>(std::ceil(std::sqrt(static_cast<double>(fruits))));
    std::size_t made = 0;
    for (std::size_t f = 0; f < fruits; ++f) {
        const double r = rng.uniform(30.0, 45.0);
        const double cx = (static_cast<double>(f % perRow) - 0.5 * static_cast<double>(perRow)) * 110.0 +
                          rng.uniform(-5.0, 5.0);
        const double cy = (static_cast<double>(f / perRow) - 0.5 * static_cast<double>(perRow)) * 110.0 +
                          rng.uniform(-5.0, 5.0);
        const double cz = rng.uniform(700.0, 1100.0);
        const std::size_t n = std::min(perFruit, points - made);
        for (std::size_t i = 0; i < n; ++i) {
            // Uniform on the hemisphere facing the camera (z toward the camera is negative).
            const double u = rng.uniform();
            const double phi = rng.uniform(0.0, 2.0 * kPi);
            const double cosTheta = u;  // [0,1): the visible half
            const double sinTheta = std::sqrt(1.0 - cosTheta * cosTheta);
            push(c, cx + r * sinTheta * std::cos(phi), cy + r * sinTheta * std::sin(phi), cz - r * cosTheta);
        }
        made += n;
    }
    return c;
}

Mask twigMask(int width, int height, std::uint64_t seed) {
    Random rng(seed);
    cv::Mat m = cv::Mat::zeros(height, width, CV_8UC1);
    const double scale = static_cast<double>(width) / 512.0;
    const int curves = 40;
    for (int k = 0; k < curves; ++k) {
        double x = rng.uniform(0.0, width);
        double y = rng.uniform(0.0, height);
        double heading = rng.uniform(0.0, 2.0 * kPi);
        const int thickness = 1 + static_cast<int>(rng.below(static_cast<std::uint32_t>(2 + 4 * scale)));
        const int steps = 20 + static_cast<int>(rng.below(60));
        for (int s = 0; s < steps; ++s) {
            heading += 0.15 * rng.normalish();
            const double nx = x + 4.0 * scale * std::cos(heading);
            const double ny = y + 4.0 * scale * std::sin(heading);
            cv::line(m, cv::Point(static_cast<int>(x), static_cast<int>(y)),
                     cv::Point(static_cast<int>(nx), static_cast<int>(ny)), cv::Scalar(255), thickness,
                     cv::LINE_8);
            x = nx;
            y = ny;
        }
    }
    Mask out;
    out.width = width;
    out.height = height;
    out.pixels.assign(m.datastart, m.dataend);
    return out;
}

const std::vector<WorkloadSpec>& workloadSpecs() {
    static const std::vector<WorkloadSpec> specs = {
        {"twig_800", WorkloadSpec::kTwig, 800, 0, 0},
        {"twig_5000", WorkloadSpec::kTwig, 5000, 0, 0},
        {"twig_50000", WorkloadSpec::kTwig, 50000, 0, 0},
        {"mask_512x424", WorkloadSpec::kMask, 0, 512, 424},
        {"mask_1920x1080", WorkloadSpec::kMask, 0, 1920, 1080},
        {"fruit_20000", WorkloadSpec::kFruit, 20000, 0, 0},
        {"fruit_50000", WorkloadSpec::kFruit, 50000, 0, 0},
        {"fruit_100000", WorkloadSpec::kFruit, 100000, 0, 0},
    };
    return specs;
}

}  // namespace pickline::bench
