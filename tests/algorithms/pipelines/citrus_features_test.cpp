// The citrus cluster features: HOG against OpenCV's HOGDescriptor, the viewpoint histograms on a
// rendered sphere and a plane, and the RBF SVM's parser and decision value.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>
#include <cstdint>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "algorithms/core/random.hpp"
#include "algorithms/pipelines/citrus_fruit/hog_descriptor.hpp"
#include "algorithms/pipelines/citrus_fruit/rbf_svm.hpp"
#include "algorithms/pipelines/citrus_fruit/viewpoint_histograms.hpp"

#if PICKLINE_HAVE_OPENCV_HOG
#include <opencv2/objdetect.hpp>
#endif

namespace pickline::pipelines {
namespace {

// Used by the OpenCV HOGDescriptor comparison, which the aarch64 build (no arm64 objdetect) leaves out.
[[maybe_unused]] std::vector<Rgb8> texturedPatch(std::uint64_t seed) {
    Random rng(seed);
    std::vector<Rgb8> p(32 * 32);
    const double cx = rng.uniform(8, 24), cy = rng.uniform(8, 24), r = rng.uniform(6, 14);
    for (int y = 0; y < 32; ++y) {
        for (int x = 0; x < 32; ++x) {
            const bool in = std::hypot(x - cx, y - cy) < r;
            const double n = rng.uniform(-25, 25);
            auto c = [&](double v) { return static_cast<std::uint8_t>(std::clamp(v + n, 0.0, 255.0)); };
            p[static_cast<std::size_t>(y * 32 + x)] =
                in ? Rgb8{c(220 - 2.0 * y), c(130 + x), c(30)} : Rgb8{c(40 + 3.0 * x), c(90), c(30 + y)};
        }
    }
    return p;
}

TEST(HogDescriptor, HasThePapersSize) {
    EXPECT_EQ(HogDescriptor::kSize, 324);
    std::vector<Rgb8> flat(32 * 32, Rgb8{100, 100, 100});
    std::array<float, HogDescriptor::kSize> out{};
    HogDescriptor().compute(flat.data(), 32, out);
    for (float v : out) EXPECT_EQ(v, 0.0f);  // no gradient anywhere
}

#if PICKLINE_HAVE_OPENCV_HOG
TEST(HogDescriptor, MatchesOpenCvsHogDescriptor) {
    const HogDescriptor hog;
    cv::HOGDescriptor ref(cv::Size(32, 32), cv::Size(16, 16), cv::Size(8, 8), cv::Size(8, 8), 9);
    double worst = 0.0;
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
        std::vector<Rgb8> patch = texturedPatch(seed);
        std::array<float, HogDescriptor::kSize> ours{};
        hog.compute(patch.data(), 32, ours);
        const cv::Mat img(32, 32, CV_8UC3, patch.data());
        std::vector<float> theirs;
        ref.compute(img, theirs);
        ASSERT_EQ(theirs.size(), ours.size());
        for (std::size_t k = 0; k < ours.size(); ++k) {
            worst = std::max(worst, std::fabs(static_cast<double>(ours[k]) - static_cast<double>(theirs[k])));
            ASSERT_NEAR(ours[k], theirs[k], 5e-4) << "seed " << seed << " value " << k;
        }
    }
    RecordProperty("largest_difference", std::to_string(worst));
}
#endif

// A depth grid of a sphere (or a plane when radius <= 0) in front of a pinhole camera.
struct Grid {
    int w = 64, h = 64;
    std::vector<float> x, y, z;
    registration::XyzPlanes planes() const {
        return {ImageView<const float>::packed(x.data(), w, h), ImageView<const float>::packed(y.data(), w, h),
                ImageView<const float>::packed(z.data(), w, h)};
    }
};

Grid render(double radius) {
    Grid g;
    g.x.assign(static_cast<std::size_t>(g.w * g.h), 0.0f);
    g.y = g.x;
    g.z = g.x;
    const double f = 200.0, zc = 600.0;
    for (int v = 0; v < g.h; ++v) {
        for (int u = 0; u < g.w; ++u) {
            const double rx = (u - 31.5) / f, ry = (v - 31.5) / f;
            double t = 0.0;
            if (radius > 0) {
                const double a = rx * rx + ry * ry + 1.0, b = -2.0 * zc, c = zc * zc - radius * radius;
                const double disc = b * b - 4 * a * c;
                if (disc < 0) continue;
                t = (-b - std::sqrt(disc)) / (2 * a);
            } else {
                t = zc;
            }
            const auto i = static_cast<std::size_t>(v * g.w + u);
            g.x[i] = static_cast<float>(rx * t);
            g.y[i] = static_cast<float>(ry * t);
            g.z[i] = static_cast<float>(t);
        }
    }
    return g;
}

struct Cloud {
    Arena arena = std::move(*Arena::create(1 << 20));
    PointCloud cloud;
    std::vector<std::uint32_t> idx;
};

void gather(const Grid& g, Cloud& c) {
    c.cloud = *PointCloud::create(c.arena, 8192, "test");
    for (int i = 0; i < g.w * g.h; ++i) {
        const auto k = static_cast<std::size_t>(i);
        if (g.z[k] > 0.0f) {
            c.idx.push_back(static_cast<std::uint32_t>(c.cloud.size()));
            c.cloud.push(g.x[k], g.y[k], g.z[k], static_cast<std::uint32_t>(i));
        }
    }
}

TEST(ViewpointHistograms, NormalsFaceTheCameraAndOnASphereAreRadial) {
    const Grid g = render(40.0);
    float n[3];
    const std::uint32_t centre = 32 * 64 + 32;
    ASSERT_TRUE(organisedNormal(g.planes(), centre, {}, n));
    EXPECT_LT(n[2], -0.99f);
    const std::uint32_t side = 32 * 64 + 40;  // right of centre: normal tilts to +x
    ASSERT_TRUE(organisedNormal(g.planes(), side, {}, n));
    const std::size_t i = side;
    const double r[3] = {double{g.x[i]}, double{g.y[i]}, double{g.z[i]} - 600.0};
    const double len = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
    EXPECT_NEAR(n[0], r[0] / len, 0.02);
    EXPECT_NEAR(n[2], r[2] / len, 0.02);
    EXPECT_FALSE(organisedNormal(g.planes(), 0, {}, n));  // at the border
}

TEST(ViewpointHistograms, SumToOneAndTellASphereFromAPlane) {
    Cloud sphere, plane;
    gather(render(40.0), sphere);
    gather(render(0.0), plane);
    const Grid gs = render(40.0), gp = render(0.0);
    std::array<float, ViewpointHistograms::kSize> hs{}, hp{};
    EXPECT_GT(viewpointHistograms(sphere.cloud, sphere.idx, gs.planes(), {}, hs), 100u);
    EXPECT_GT(viewpointHistograms(plane.cloud, plane.idx, gp.planes(), {}, hp), 1000u);
    double sumVa = 0.0, sumPairs = 0.0;
    for (int k = 0; k < 12; ++k) sumVa += static_cast<double>(hs[static_cast<std::size_t>(k)]);
    for (int k = 12; k < 39; ++k) sumPairs += static_cast<double>(hs[static_cast<std::size_t>(k)]);
    EXPECT_NEAR(sumVa, 1.0, 1e-5);
    EXPECT_NEAR(sumPairs, 1.0, 1e-5);
    // A plane facing the camera: every normal within a few degrees of the view direction.
    EXPECT_GT(hp[0] + hp[1], 0.99f);
    // A sphere: normals spread over many viewpoint bins.
    int used = 0;
    for (int k = 0; k < 12; ++k) used += hs[static_cast<std::size_t>(k)] > 0.01f;
    EXPECT_GE(used, 6);
}

std::string svmText(std::size_t n, double gamma, double intercept, const std::vector<std::vector<double>>& sv,
                    const std::vector<double>& coef) {
    char buf[128];
    std::string t;
    std::snprintf(buf, sizeof buf, "# test\npickline-svm 1\nfeatures %zu\ngamma %.17g\nintercept %.17g\nmean", n, gamma,
                  intercept);
    t.append(buf);
    for (std::size_t k = 0; k < n; ++k) t.append(" 1");
    t.append("\nscale");
    for (std::size_t k = 0; k < n; ++k) t.append(" 2");
    std::snprintf(buf, sizeof buf, "\nsupport_vectors %zu\n", sv.size());
    t.append(buf);
    for (std::size_t i = 0; i < sv.size(); ++i) {
        std::snprintf(buf, sizeof buf, "sv %.17g", coef[i]);
        t.append(buf);
        for (double v : sv[i]) {
            std::snprintf(buf, sizeof buf, " %.17g", v);
            t.append(buf);
        }
        t.append("\n");
    }
    return t;
}

TEST(RbfSvm, DecisionIsTheScaledKernelSum) {
    const std::vector<std::vector<double>> sv = {{0.0, 0.5, 1.0}, {-1.0, 0.0, 0.25}};
    const std::vector<double> coef = {0.75, -1.25};
    auto svm = RbfSvm::parse(svmText(3, 0.5, 0.125, sv, coef), 3, "t.svm");
    ASSERT_TRUE(svm.has_value()) << svm.error().message();
    const float x[3] = {1.5f, 2.0f, 3.0f};
    double expect = 0.125;
    for (std::size_t i = 0; i < 2; ++i) {
        double d2 = 0.0;
        for (std::size_t k = 0; k < 3; ++k) {
            const double z = (static_cast<double>(x[k]) - 1.0) / 2.0;
            d2 += (z - sv[i][k]) * (z - sv[i][k]);
        }
        expect += coef[i] * std::exp(-0.5 * d2);
    }
    EXPECT_NEAR(svm->decision(x), expect, 1e-12);
    EXPECT_EQ(svm->supportVectors(), 2u);
}

TEST(RbfSvm, RejectsMalformedFiles) {
    const std::vector<std::vector<double>> sv = {{0.0, 0.5, 1.0}};
    const std::string good = svmText(3, 0.5, 0.0, sv, {1.0});
    EXPECT_FALSE(RbfSvm::parse(good, 4, "t.svm").has_value());  // wrong feature count
    auto cut = RbfSvm::parse(good.substr(0, good.size() - 6), 3, "t.svm");
    ASSERT_FALSE(cut.has_value());
    EXPECT_NE(std::string(cut.error().message()).find("support vector 1 of 1"), std::string::npos)
        << cut.error().message();
    std::string zeroScale = good;
    zeroScale[zeroScale.find("scale 2") + 6] = '0';
    EXPECT_FALSE(RbfSvm::parse(zeroScale, 3, "t.svm").has_value());
    EXPECT_FALSE(RbfSvm::parse("pickline-svm 2\n", 3, "t.svm").has_value());
    std::string trailing = good;
    trailing.append("sv 1 2 3 4\n");
    EXPECT_FALSE(RbfSvm::parse(trailing, 3, "t.svm").has_value());
}

}  // namespace
}  // namespace pickline::pipelines

namespace pickline::pipelines {
namespace {

constexpr std::size_t kFeatures = 366;

std::string readSourceFile(const char* relative) {
    const char* root = std::getenv("PICKLINE_SOURCE_DIR");
    std::ifstream in(std::string(root != nullptr ? root : ".") + "/" + relative, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The committed model against scikit-learn's decision values on the same feature vectors
// (fixture written by tools/citrus/train_svm.py --check).
TEST(RbfSvm, CommittedModelMatchesScikitLearn) {
    const std::string model = readSourceFile("models/citrus/citrus-svm.txt");
    ASSERT_FALSE(model.empty()) << "models/citrus/citrus-svm.txt not found (PICKLINE_SOURCE_DIR)";
    auto svm = RbfSvm::parse(model, kFeatures, "citrus-svm.txt");
    ASSERT_TRUE(svm.has_value()) << svm.error().message();
    std::istringstream fixture(readSourceFile("tests/algorithms/pipelines/fixtures/citrus_svm_check.txt"));
    std::string line;
    int checked = 0, positive = 0;
    while (std::getline(fixture, line)) {
        if (line.empty() || line[0] == '#') continue;
        std::istringstream in(line);
        double sklearn = 0.0, written = 0.0;
        in >> sklearn >> written;
        std::vector<float> x(kFeatures);
        for (float& v : x) in >> v;
        ASSERT_TRUE(static_cast<bool>(in)) << "short fixture line";
        const double ours = svm->decision(x);
        EXPECT_NEAR(ours, sklearn, 1e-6 + 1e-6 * std::fabs(sklearn)) << "fixture line " << checked;
        EXPECT_NEAR(ours, written, 1e-7 + 1e-7 * std::fabs(written)) << "fixture line " << checked;
        positive += ours > 0.0;
        ++checked;
    }
    EXPECT_GE(checked, 10);
    EXPECT_GT(positive, 0);
}

}  // namespace
}  // namespace pickline::pipelines
