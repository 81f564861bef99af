#include "algorithms/detection/dnn_detector.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/drivers/replay/replay_fixture.hpp"
#include "tests/support/alloc_guard.hpp"

namespace pickline::detection {
namespace {

using ::testing::HasSubstr;

// tools/detfixture/make_test_detector.py writes these (tests run from the source root).
const std::string kData = "tests/data/detection/";
const std::string kModel = kData + "tiny_det.onnx";
constexpr int kSize = 64, kRows = 240, kColumns = 6;
// OpenCV dnn against PyTorch on the same float32 input: box coordinates up to ~200 px differ by a
// few float32 ulp after the sums of the convolutions; scores (0..1) by far less.
constexpr float kCoordinateTolerance = 1e-3f;
constexpr float kScoreTolerance = 1e-5f;

std::vector<char> readBytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    EXPECT_TRUE(in.good()) << path;
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::vector<Rgb8> testImage() {
    const std::vector<char> b = readBytes(kData + "tiny_det_input.rgb");
    EXPECT_EQ(b.size(), static_cast<std::size_t>(kSize * kSize * 3));
    std::vector<Rgb8> img(b.size() / 3);
    std::memcpy(img.data(), b.data(), img.size() * 3);
    return img;
}

struct Configured {
    Arena arena;
    DnnDetector det;
    std::vector<Detection> storage = std::vector<Detection>(300);
    FixedVector<Detection> out{std::span<Detection>(storage)};
};

std::unique_ptr<Configured> loadConfigured(const std::string& model, int w, int h) {
    auto det = DnnDetector::load(model);
    EXPECT_TRUE(det.has_value()) << (det ? "" : det.error().message());
    if (!det) return nullptr;
    Arena sizing = Arena::sizing();
    EXPECT_TRUE(det->configure(w, h, 300, sizing).has_value());
    auto arena = Arena::create(sizing.used());
    EXPECT_TRUE(arena.has_value());
    auto c = std::make_unique<Configured>(Configured{std::move(*arena), std::move(*det)});
    const Status s = c->det.configure(w, h, 300, c->arena);
    EXPECT_TRUE(s.has_value()) << (s ? "" : s.error().message());
    EXPECT_EQ(c->arena.used(), sizing.used());
    return c;
}

TEST(DnnDetector, OutputEqualsPyTorchsAndDecodesToTheReferenceDetections) {
    auto c = loadConfigured(kModel, kSize, kSize);
    ASSERT_TRUE(c);
    const std::vector<Rgb8> img = testImage();
    auto stats = c->det.detect(ConstColourView::packed(img.data(), kSize, kSize), c->out);
    ASSERT_TRUE(stats.has_value()) << stats.error().message();
    const cv::Mat& out = c->det.output();
    ASSERT_EQ(out.total(), static_cast<std::size_t>(kRows * kColumns));
    const std::vector<char> b = readBytes(kData + "tiny_det_output.f32");
    ASSERT_EQ(b.size(), out.total() * sizeof(float));
    std::vector<float> ref(out.total());
    std::memcpy(ref.data(), b.data(), b.size());
    float worstBox = 0.0f, worstScore = 0.0f;
    for (std::size_t i = 0; i < ref.size(); ++i) {
        const float d = std::abs(out.ptr<float>()[i] - ref[i]);
        if (i % kColumns < 4) worstBox = std::max(worstBox, d);
        else worstScore = std::max(worstScore, d);
    }
    std::printf("dnn detector vs torch: max |difference| %.3g on boxes, %.3g on scores\n",
                static_cast<double>(worstBox), static_cast<double>(worstScore));
    EXPECT_LE(worstBox, kCoordinateTolerance);
    EXPECT_LE(worstScore, kScoreTolerance);

    // The script's numpy decoder, at the card's thresholds; the image is the input size, so the
    // letterbox is the identity.
    std::istringstream expected(test::readFile(kData + "tiny_det_expected.txt"));
    std::string line;
    std::size_t n = 0;
    while (std::getline(expected, line)) {
        if (line.empty() || line[0] == '#') continue;
        float x0, y0, x1, y1, score;
        int cls;
        ASSERT_EQ(std::sscanf(line.c_str(), "%f %f %f %f %f %d", &x0, &y0, &x1, &y1, &score, &cls), 6);
        ASSERT_LT(n, c->out.size());
        const Detection& d = c->out[n++];
        const auto clip = [](float v) { return std::clamp(v, 0.0f, static_cast<float>(kSize)); };
        EXPECT_NEAR(d.x0_px, clip(x0), kCoordinateTolerance) << n;
        EXPECT_NEAR(d.y0_px, clip(y0), kCoordinateTolerance) << n;
        EXPECT_NEAR(d.x1_px, clip(x1), kCoordinateTolerance) << n;
        EXPECT_NEAR(d.y1_px, clip(y1), kCoordinateTolerance) << n;
        EXPECT_NEAR(d.score, score, 1e-5f) << n;
        EXPECT_EQ(d.classId, cls);
    }
    EXPECT_EQ(c->out.size(), n);
    EXPECT_GE(n, 3u);
    EXPECT_EQ(stats->kept, n);
}

TEST(DnnDetector, LetterboxPadsTheInputAndMapsBoxesIntoTheColourImage) {
    // 96x48 colour into 64x64: content 64x32 at top 16, the border grey 114 / 255.
    auto c = loadConfigured(kModel, 96, 48);
    ASSERT_TRUE(c);
    std::vector<Rgb8> img(96 * 48, Rgb8{200, 40, 50});
    auto stats = c->det.detect(ConstColourView::packed(img.data(), 96, 48), c->out);
    ASSERT_TRUE(stats.has_value()) << stats.error().message();
    const float* blob = c->det.inputBlob().ptr<float>();
    const float grey = 114.0f / 255.0f;
    EXPECT_FLOAT_EQ(blob[0], grey);                              // top border, channel 0
    EXPECT_FLOAT_EQ(blob[15 * kSize + 10], grey);
    EXPECT_FLOAT_EQ(blob[16 * kSize + 10], 200.0f / 255.0f);     // first content row
    EXPECT_FLOAT_EQ(blob[47 * kSize + 10], 200.0f / 255.0f);
    EXPECT_FLOAT_EQ(blob[48 * kSize + 10], grey);
    EXPECT_FLOAT_EQ(blob[kSize * kSize + 20 * kSize + 3], 40.0f / 255.0f);  // channel 1 (g)
    const BoxMapping& m = c->det.mapping();
    EXPECT_FLOAT_EQ(m.scaleX, 1.5f);
    EXPECT_FLOAT_EQ(m.scaleY, 1.5f);
    EXPECT_FLOAT_EQ(m.offsetY, 16.0f);
    for (const Detection& d : c->out) {
        EXPECT_GE(d.x0_px, 0.0f);
        EXPECT_LE(d.x1_px, 96.0f);
        EXPECT_GE(d.y0_px, 0.0f);
        EXPECT_LE(d.y1_px, 48.0f);
        EXPECT_LE(d.x0_px, d.x1_px);
    }
}

TEST(DnnDetector, CardMismatchesAreRefusedAtLoad) {
    auto rows = DnnDetector::load(kData + "tiny_det_wrong_rows.onnx");
    ASSERT_FALSE(rows.has_value());
    EXPECT_THAT(rows.error().message(),
                HasSubstr("tiny_det_wrong_rows.onnx: output [1, 192, 6] does not match its card"));
    EXPECT_THAT(rows.error().message(), HasSubstr("output.rows 240, output.classes names 1: expected [1, 240, 6]"));

    test::TempDir dir;
    const auto copyWith = [&](const std::string& from, const std::string& to) {
        std::filesystem::copy_file(kModel, dir.file("tiny_det.onnx"), std::filesystem::copy_options::overwrite_existing);
        std::string card = test::readFile(kData + "tiny_det.card.toml");
        const std::size_t at = card.find(from);
        EXPECT_NE(at, std::string::npos) << from;
        if (at != std::string::npos) card.replace(at, from.size(), to);
        test::writeTextFile(dir.file("tiny_det.card.toml"), card);
        return dir.file("tiny_det.onnx");
    };
    auto classes = DnnDetector::load(copyWith("classes = [\"litchi\"]", "classes = [\"litchi\", \"leaf\"]"));
    ASSERT_FALSE(classes.has_value());
    EXPECT_THAT(classes.error().message(), HasSubstr("output [1, 240, 6] does not match its card"));
    EXPECT_THAT(classes.error().message(), HasSubstr("expected [1, 240, 7]"));
    auto size = DnnDetector::load(copyWith("width = 64", "width = 48"));
    ASSERT_FALSE(size.has_value());  // a 48x64 input gives other rows (or fails in the net)
    auto sha = DnnDetector::load(copyWith("sha256 = \"", "sha256 = \"0"));
    ASSERT_FALSE(sha.has_value());
    auto seg = DnnDetector::load("tests/data/dnn/tiny_seg.onnx");
    ASSERT_FALSE(seg.has_value());
    EXPECT_THAT(seg.error().message(),
                HasSubstr("tiny_seg.card.toml: kind: \"segmentation\", but this model is used as a detection model"));
    auto missing = DnnDetector::load(dir.file("none.onnx"));
    ASSERT_FALSE(missing.has_value());
    EXPECT_THAT(missing.error().message(), HasSubstr("cannot open the model card"));
}

TEST(DnnDetector, WrongFrameSizeIsAnError) {
    auto c = loadConfigured(kModel, kSize, kSize);
    ASSERT_TRUE(c);
    std::vector<Rgb8> img(32 * 32);
    auto r = c->det.detect(ConstColourView::packed(img.data(), 32, 32), c->out);
    ASSERT_FALSE(r.has_value());
    EXPECT_THAT(r.error().message(), HasSubstr("colour frame 32x32, configured for 64x64"));
}

// OpenCV dnn's setInput and forward allocate on every call (see dnn_detector.hpp); preprocessing
// and decoding must not. The per-frame figure of the two is printed.
TEST(DnnDetector, AllocatesNothingOutsideTheForwardPass) {
    auto c = loadConfigured(kModel, 640, 480);
    ASSERT_TRUE(c);
    std::vector<Rgb8> img(640 * 480, Rgb8{120, 80, 60});
    const ConstColourView view = ConstColourView::packed(img.data(), 640, 480);
    ASSERT_TRUE(c->det.detect(view, c->out).has_value());
    constexpr int kFrames = 100;
    std::uint64_t outside = 0, inside = 0, insideNew = 0;
    for (int f = 0; f < kFrames; ++f) {
        test::AllocationGuard pre;
        ASSERT_TRUE(c->det.preprocess(view).has_value());
        outside += pre.total();
        test::AllocationGuard net;
        ASSERT_TRUE(c->det.runNet().has_value());
        inside += net.total();
        insideNew += net.counts().operatorNew;
        test::AllocationGuard dec;
        ASSERT_TRUE(c->det.decode(c->out).has_value());
        outside += dec.total();
    }
    std::printf("dnn detector (tiny_det, 64x64 input, 640x480 frames, %d frames): %.1f allocations per frame in "
                "setInput + forward (%.1f by operator new), %llu outside them\n",
                kFrames, static_cast<double>(inside) / kFrames, static_cast<double>(insideNew) / kFrames,
                static_cast<unsigned long long>(outside));
    EXPECT_EQ(outside, 0u);
}

}  // namespace
}  // namespace pickline::detection
