#include "tests/algorithms/skeleton/synthetic_twigs.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "algorithms/core/random.hpp"

namespace pickline::test {

int componentCount8(const TestImage& image) {
    std::vector<std::uint8_t> seen(image.pixels.size(), 0);
    std::vector<int> stack;
    int components = 0;
    for (int y = 0; y < image.height; ++y) {
        for (int x = 0; x < image.width; ++x) {
            const auto i = static_cast<std::size_t>(y * image.width + x);
            if (image.pixels[i] == 0 || seen[i] != 0) continue;
            ++components;
            seen[i] = 1;
            stack.push_back(static_cast<int>(i));
            while (!stack.empty()) {
                const int p = stack.back();
                stack.pop_back();
                const int px = p % image.width, py = p / image.width;
                for (int dy = -1; dy <= 1; ++dy) {
                    for (int dx = -1; dx <= 1; ++dx) {
                        const int nx = px + dx, ny = py + dy;
                        if (image.get(nx, ny) == 0) continue;
                        const auto n = static_cast<std::size_t>(ny * image.width + nx);
                        if (seen[n] != 0) continue;
                        seen[n] = 1;
                        stack.push_back(static_cast<int>(n));
                    }
                }
            }
        }
    }
    return components;
}

namespace {

struct Point {
    double x;
    double y;
};

void stampDisc(TestImage& image, Point c, double radius, std::uint8_t label, bool overwrite) {
    const int x0 = static_cast<int>(std::floor(c.x - radius));
    const int x1 = static_cast<int>(std::ceil(c.x + radius));
    const int y0 = static_cast<int>(std::floor(c.y - radius));
    const int y1 = static_cast<int>(std::ceil(c.y + radius));
    for (int y = std::max(y0, 0); y <= std::min(y1, image.height - 1); ++y) {
        for (int x = std::max(x0, 0); x <= std::min(x1, image.width - 1); ++x) {
            const double dx = x - c.x, dy = y - c.y;
            if (dx * dx + dy * dy > radius * radius) continue;
            if (overwrite || image.at(x, y) == 0) image.at(x, y) = label;
        }
    }
}

Point bezier(Point a, Point b, Point c, double t) {
    const double u = 1.0 - t;
    return {u * u * a.x + 2.0 * u * t * b.x + t * t * c.x, u * u * a.y + 2.0 * u * t * b.y + t * t * c.y};
}

double distance(Point a, Point b) { return std::sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y)); }

// Draws the curve a-b-c as a twig and returns its points at `samples` + 1 even steps of t.
std::vector<Point> drawCurve(TestImage& image, Point a, Point b, Point c, double radius) {
    const double length = distance(a, b) + distance(b, c);
    const int samples = std::max(2, static_cast<int>(length * 3.0));
    std::vector<Point> points;
    for (int i = 0; i <= samples; ++i) {
        const Point p = bezier(a, b, c, static_cast<double>(i) / samples);
        points.push_back(p);
        stampDisc(image, p, radius, 2, false);
    }
    return points;
}

}  // namespace

TestImage makeTwigScene(const TwigSceneParams& params) {
    TestImage image(params.width, params.height);
    Random random(params.seed);
    const double scale = params.width / 512.0;
    const double w = params.width, h = params.height;
    for (int t = 0; t < params.twigs; ++t) {
        // Twigs hang from the upper part of the frame, bending sideways.
        const Point a{random.uniform(0.08 * w, 0.92 * w), random.uniform(0.05 * h, 0.35 * h)};
        const double len = random.uniform(110.0, 190.0) * scale;
        const double bend = random.uniform(-0.5, 0.5) * len;
        const Point c{std::clamp(a.x + random.uniform(-0.4, 0.4) * len, 4.0, w - 5.0),
                      std::clamp(a.y + len, 4.0, h - 5.0)};
        const Point b{std::clamp((a.x + c.x) / 2.0 + bend, 4.0, w - 5.0), (a.y + c.y) / 2.0};
        const std::vector<Point> points = drawCurve(image, a, b, c, params.twigRadius_px * scale);
        for (int s = 0; s < params.sideBranches; ++s) {
            const Point root = points[random.below(static_cast<std::uint32_t>(points.size()))];
            const double side = random.uniform(8.0, 30.0) * scale;
            const double dir = random.below(2) == 0 ? -1.0 : 1.0;
            const Point tip{std::clamp(root.x + dir * side, 2.0, w - 3.0),
                            std::clamp(root.y + random.uniform(-0.6, 0.9) * side, 2.0, h - 3.0)};
            const Point mid{(root.x + tip.x) / 2.0 + random.uniform(-3.0, 3.0),
                            (root.y + tip.y) / 2.0 + random.uniform(-3.0, 3.0)};
            drawCurve(image, root, mid, tip, params.twigRadius_px * scale);
        }
        if (t >= params.fruitlessTwigs) {
            // A bunch of fruit at the lower end, touching the twig.
            const int fruits = 2 + static_cast<int>(random.below(4));
            for (int f = 0; f < fruits; ++f) {
                const double r = random.uniform(6.0, 12.0) * scale;
                const Point centre{c.x + random.uniform(-1.2, 1.2) * r,
                                   c.y + random.uniform(0.3, 1.5) * r};
                stampDisc(image, centre, r, 1, true);
            }
        }
    }
    // Depth holes in the aligned map.
    for (auto& v : image.pixels) {
        if (v == 2 && random.uniform() < params.holeFraction) v = 0;
    }
    return image;
}

TestImage makeRandomMask(int width, int height, double density, int grow, std::uint64_t seed) {
    TestImage image(width, height);
    Random random(seed);
    for (auto& v : image.pixels) v = random.uniform() < density ? 1 : 0;
    for (int round = 0; round < grow; ++round) {
        TestImage next = image;
        for (int y = 0; y < height; ++y) {
            for (int x = 0; x < width; ++x) {
                if (image.get(x - 1, y) | image.get(x + 1, y) | image.get(x, y - 1) | image.get(x, y + 1)) {
                    next.at(x, y) = 1;
                }
            }
        }
        image = next;
    }
    return image;
}

std::uint64_t fnv1a(const TestImage& image) {
    std::uint64_t h = 1469598103934665603ULL;
    for (const std::uint8_t v : image.pixels) {
        h ^= v;
        h *= 1099511628211ULL;
    }
    return h;
}

}  // namespace pickline::test
