#include "algorithms/segmentation/dnn/dnn_segmenter.hpp"

#include <cmath>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "algorithms/core/labels.hpp"
#include "algorithms/core/sha256.hpp"
#include "drivers/image_io/png.hpp"
#include "tests/drivers/replay/replay_fixture.hpp"
#include "tests/support/alloc_guard.hpp"

namespace pickline::segmentation {
namespace {

using ::testing::HasSubstr;

// tools/segtrain/make_test_models.py writes these (tests run from the source root).
const std::string kData = "tests/data/dnn/";
const std::string kModel = kData + "tiny_seg.onnx";
constexpr int kInW = 64, kInH = 48, kOutW = 32, kOutH = 24, kClasses = 3;
// OpenCV dnn against PyTorch on the same float32 input: both sum the same products in another
// order, so the logits (of order 1) differ by a few ulp; 1e-4 absolute leaves a wide margin.
constexpr float kLogitTolerance = 1e-4f;

std::vector<char> readBytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    EXPECT_TRUE(in.good()) << path;
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::vector<Rgb8> testImage() {
    const std::vector<char> b = readBytes(kData + "tiny_seg_input.rgb");
    EXPECT_EQ(b.size(), static_cast<std::size_t>(kInW * kInH * 3));
    std::vector<Rgb8> img(b.size() / 3);
    std::memcpy(img.data(), b.data(), img.size() * 3);
    return img;
}

// PyTorch's logits, [1, 3, 24, 32] float32 little-endian.
std::vector<float> torchLogits() {
    const std::vector<char> b = readBytes(kData + "tiny_seg_logits.f32");
    EXPECT_EQ(b.size(), static_cast<std::size_t>(kClasses * kOutW * kOutH) * sizeof(float));
    std::vector<float> v(b.size() / sizeof(float));
    std::memcpy(v.data(), b.data(), b.size());
    return v;
}

float logitAt(const std::vector<float>& l, int c, int x, int y) {
    return l[static_cast<std::size_t>((c * kOutH + y) * kOutW + x)];
}

struct Configured {
    Arena arena;
    DnnSegmenter seg;
};

// Loads `model`, sizes and configures it for colour frames of w x h.
std::unique_ptr<Configured> loadConfigured(const std::string& model, int w, int h) {
    auto seg = DnnSegmenter::load(model);
    EXPECT_TRUE(seg.has_value()) << (seg ? "" : seg.error().message());
    if (!seg) return nullptr;
    Arena sizing = Arena::sizing();
    EXPECT_TRUE(seg->configure(w, h, sizing).has_value());
    auto arena = Arena::create(sizing.used());
    EXPECT_TRUE(arena.has_value());
    auto c = std::make_unique<Configured>(Configured{std::move(*arena), std::move(*seg)});
    EXPECT_TRUE(c->seg.configure(w, h, c->arena).has_value());
    EXPECT_EQ(c->arena.used(), sizing.used());
    return c;
}

// A copy of tiny_seg (model and card) in `dir`, the card edited by `from` -> `to` replacements.
std::string copyWithCard(const test::TempDir& dir, const std::vector<std::pair<std::string, std::string>>& edits,
                         const std::string& name = "tiny_seg") {
    std::filesystem::copy_file(kModel, dir.file(name + ".onnx"));
    std::string card = test::readFile(kData + "tiny_seg.card.toml");
    for (const auto& [from, to] : edits) {
        const std::size_t at = card.find(from);
        EXPECT_NE(at, std::string::npos) << from;
        if (at != std::string::npos) card.replace(at, from.size(), to);
    }
    test::writeTextFile(dir.file(name + ".card.toml"), card);
    return dir.file(name + ".onnx");
}

TEST(DnnSegmenter, OpenCvLogitsEqualPyTorchsWithinTolerance) {
    auto c = loadConfigured(kModel, kInW, kInH);
    ASSERT_TRUE(c);
    const std::vector<Rgb8> img = testImage();
    ASSERT_TRUE(c->seg.forward(ConstColourView::packed(img.data(), kInW, kInH)).has_value());
    const cv::Mat& out = c->seg.logits();
    ASSERT_EQ(out.dims, 4);
    ASSERT_EQ(out.total(), static_cast<std::size_t>(kClasses * kOutH * kOutW));
    const std::vector<float> ref = torchLogits();
    const float* ours = out.ptr<float>();
    float worst = 0.0f, largest = 0.0f;
    for (std::size_t i = 0; i < ref.size(); ++i) {
        worst = std::max(worst, std::abs(ours[i] - ref[i]));
        largest = std::max(largest, std::abs(ref[i]));
    }
    std::printf("dnn vs torch: max |logit difference| %.3g over %zu logits (largest |logit| %.3g)\n",
                static_cast<double>(worst), ref.size(), static_cast<double>(largest));
    EXPECT_LE(worst, kLogitTolerance);
    EXPECT_GT(largest, 0.1f);  // the comparison is not between zeros
}

// Labels as the segmenter should give them from `logits`: argmax mapped through `labelOf`, then
// nearest upscaling by 2 to the input size. Pixels whose top two logits are nearly equal are
// marked 255 (either answer is right).
std::vector<std::uint8_t> expectedArgmax(const std::vector<float>& logits, const std::uint8_t (&labelOf)[3]) {
    std::vector<std::uint8_t> out(static_cast<std::size_t>(kInW * kInH));
    for (int y = 0; y < kInH; ++y) {
        for (int x = 0; x < kInW; ++x) {
            int best = 0;
            float second = -1e30f;
            for (int k = 1; k < kClasses; ++k) {
                const float v = logitAt(logits, k, x / 2, y / 2);
                if (v > logitAt(logits, best, x / 2, y / 2)) {
                    second = logitAt(logits, best, x / 2, y / 2);
                    best = k;
                } else {
                    second = std::max(second, v);
                }
            }
            const bool tie = logitAt(logits, best, x / 2, y / 2) - second < 10 * kLogitTolerance;
            out[static_cast<std::size_t>(y * kInW + x)] = tie ? 255 : labelOf[best];
        }
    }
    return out;
}

int mismatches(const std::vector<std::uint8_t>& got, const std::vector<std::uint8_t>& expect) {
    int n = 0;
    for (std::size_t i = 0; i < got.size(); ++i) n += expect[i] != 255 && got[i] != expect[i];
    return n;
}

TEST(DnnSegmenter, LabelsAreTheArgmaxInCardClassOrderUpscaledToTheColourSize) {
    const std::vector<Rgb8> img = testImage();
    const std::vector<float> logits = torchLogits();
    test::TempDir dir;
    struct Case {
        std::string model;
        std::uint8_t labelOf[3];
    } cases[] = {
        {kModel, {kLabelBackground, kLabelFruit, kLabelTwig}},
        {copyWithCard(dir, {{"[\"background\", \"fruit\", \"twig\"]", "[\"twig\", \"background\", \"fruit\"]"}}),
         {kLabelTwig, kLabelBackground, kLabelFruit}},
    };
    for (const Case& k : cases) {
        auto c = loadConfigured(k.model, kInW, kInH);
        ASSERT_TRUE(c);
        std::vector<std::uint8_t> labels(img.size(), 99);
        ASSERT_TRUE(c->seg.segment(ConstColourView::packed(img.data(), kInW, kInH),
                                   LabelView::packed(labels.data(), kInW, kInH)).has_value());
        const std::vector<std::uint8_t> expect = expectedArgmax(logits, k.labelOf);
        EXPECT_EQ(mismatches(labels, expect), 0) << k.model;
        int counts[3] = {};
        for (std::uint8_t l : labels) counts[l < 3 ? l : 0] += 1;
        EXPECT_GT(std::min({counts[0], counts[1], counts[2]}), 0) << "every class appears: the test can tell them apart";
    }
}

TEST(DnnSegmenter, ThresholdDecisionTakesTheMostProbableClassOverItsThreshold) {
    const std::vector<Rgb8> img = testImage();
    const std::vector<float> logits = torchLogits();
    test::TempDir dir;
    const double thresholds[3] = {0.6, 0.5, 0.95};
    const std::string model = copyWithCard(
        dir, {{"decision = \"argmax\"", "decision = \"threshold\"\nthresholds = [0.6, 0.5, 0.95]"}});
    auto c = loadConfigured(model, kInW, kInH);
    ASSERT_TRUE(c);
    std::vector<std::uint8_t> labels(img.size(), 99);
    ASSERT_TRUE(c->seg.segment(ConstColourView::packed(img.data(), kInW, kInH),
                               LabelView::packed(labels.data(), kInW, kInH)).has_value());
    int checked = 0, wrong = 0, background = 0;
    for (int y = 0; y < kInH; ++y) {
        for (int x = 0; x < kInW; ++x) {
            double e[3], sum = 0.0;
            for (int k = 0; k < 3; ++k) sum += e[k] = std::exp(static_cast<double>(logitAt(logits, k, x / 2, y / 2)));
            int best = -1;
            bool near = false;
            for (int k = 0; k < 3; ++k) {
                const double p = e[k] / sum;
                near = near || std::abs(p - thresholds[k]) < 1e-3;
                if (p > thresholds[k] && (best < 0 || p > e[best] / sum)) best = k;
            }
            if (near) continue;
            const auto expect = static_cast<std::uint8_t>(best < 0 ? int{kLabelBackground} : best);
            wrong += labels[static_cast<std::size_t>(y * kInW + x)] != expect;
            background += best < 0;
            ++checked;
        }
    }
    EXPECT_EQ(wrong, 0);
    EXPECT_GT(checked, kInW * kInH * 9 / 10);
    EXPECT_GT(background, 0);
    EXPECT_LT(background, checked);
    std::printf("threshold decision: %d pixels checked, %d with no class over its threshold\n", checked, background);
}

// Counts what one model's per-frame path allocates over `frames` frames after warm-up, on a
// camera-sized frame (so that the resize and the upscaling do real work), prints it, and checks
// that everything outside setInput + forward allocates nothing.
void expectNothingOutsideTheForwardPass(const std::string& model, int frames) {
    constexpr int kW = 640, kH = 480;
    auto c = loadConfigured(model, kW, kH);
    ASSERT_TRUE(c);
    std::vector<Rgb8> colour(static_cast<std::size_t>(kW * kH));
    for (std::size_t i = 0; i < colour.size(); ++i) {
        colour[i] = Rgb8{static_cast<std::uint8_t>(i * 7), static_cast<std::uint8_t>(i >> 3), static_cast<std::uint8_t>(i >> 9)};
    }
    std::vector<std::uint8_t> labels(colour.size());
    const ConstColourView in = ConstColourView::packed(colour.data(), kW, kH);
    const LabelView out = LabelView::packed(labels.data(), kW, kH);
    for (int i = 0; i < 5; ++i) ASSERT_TRUE(c->seg.segment(in, out).has_value());  // warm-up
    std::uint64_t outside = 0, net = 0, netNew = 0, netMin = UINT64_MAX, netMax = 0;
    for (int i = 0; i < frames; ++i) {
        test::AllocationGuard g;
        ASSERT_TRUE(c->seg.preprocess(in).has_value());
        outside += g.total();
        g.restart();
        ASSERT_TRUE(c->seg.runNet().has_value());
        const test::AllocationCounts n = g.counts();
        net += n.total();
        netNew += n.operatorNew;
        netMin = std::min(netMin, n.total());
        netMax = std::max(netMax, n.total());
        g.restart();
        ASSERT_TRUE(c->seg.decide(out).has_value());
        outside += g.total();
    }
    test::AllocationGuard whole;
    ASSERT_TRUE(c->seg.segment(in, out).has_value());
    const std::uint64_t oneSegment = whole.total();
    const ModelCard& card = c->seg.card();
    std::printf("dnn segment() of %s, %dx%d colour -> %dx%d net -> %dx%d labels, over %d frames after warm-up: "
                "setInput + forward %.2f allocations per frame (%llu..%llu; %s%.2f by operator new), "
                "%llu outside them; one whole segment(): %llu\n",
                model.c_str(), kW, kH, card.input.width, card.input.height, card.output.width, card.output.height,
                frames, static_cast<double>(net) / frames, static_cast<unsigned long long>(netMin),
                static_cast<unsigned long long>(netMax),
                test::allocationCountsFromSanitizer() ? "sanitizer hook, kinds not told apart; " : "",
                static_cast<double>(netNew) / frames, static_cast<unsigned long long>(outside),
                static_cast<unsigned long long>(oneSegment));
    EXPECT_EQ(outside, 0u);
    EXPECT_GE(oneSegment, netMin);
    EXPECT_LE(oneSegment, netMax) << "segment() allocates only what its forward pass does";
}

TEST(DnnSegmenter, AllocatesNothingOutsideTheForwardPass) {
    expectNothingOutsideTheForwardPass(kModel, 200);
    // The demo model of models/seg (tools/segtrain): fewer frames, each some 20 ms.
    expectNothingOutsideTheForwardPass("models/seg/demo-seg.onnx", 20);
}

TEST(DnnSegmenter, FramesOfAnotherSizeAreErrorsNotCrashes) {
    auto c = loadConfigured(kModel, 32, 24);
    ASSERT_TRUE(c);
    std::vector<Rgb8> colour(64 * 48);
    std::vector<std::uint8_t> labels(64 * 48);
    auto s = c->seg.segment(ConstColourView::packed(colour.data(), 64, 48), LabelView::packed(labels.data(), 64, 48));
    ASSERT_FALSE(s.has_value());
    EXPECT_THAT(s.error().message(), HasSubstr("colour frame 64x48, configured for 32x24"));
    s = c->seg.segment(ConstColourView::packed(colour.data(), 32, 24), LabelView::packed(labels.data(), 24, 32));
    ASSERT_FALSE(s.has_value());
    EXPECT_THAT(s.error().message(), HasSubstr("differ"));
    EXPECT_TRUE(c->seg.segment(ConstColourView::packed(colour.data(), 32, 24),
                               LabelView::packed(labels.data(), 32, 24)).has_value());
    EXPECT_EQ(std::string(c->seg.description()), "dnn " + kModel);
    EXPECT_THAT(c->seg.details(), HasSubstr("output 32x24 nchw, classes [background, fruit, twig], argmax"));
}

// The demo model of models/seg (tools/segtrain/train.py) through the segmenter: its card passes
// every load-time check, and OpenCV dnn's logits after the segmenter's own preprocessing equal
// the PyTorch logits the training tool wrote (tests/data/segmentation/demo-seg-fixture, 1e-4
// absolute, as its README states).
TEST(DnnSegmenter, DemoModelLoadsAndMatchesItsPyTorchFixture) {
    const std::string fixture = "tests/data/segmentation/demo-seg-fixture/";
    auto c = loadConfigured("models/seg/demo-seg.onnx", 320, 192);
    ASSERT_TRUE(c);
    const ModelCard& card = c->seg.card();
    ASSERT_EQ(card.input.width, 320);
    ASSERT_EQ(card.input.height, 192);
    auto scratch = Arena::create(std::size_t{4} << 20);
    ASSERT_TRUE(scratch.has_value());
    auto png = PngReader::create(*scratch, std::size_t{1} << 20, PngReader::scratchBytesFor(320));
    ASSERT_TRUE(png.has_value());
    std::vector<Rgb8> img(320 * 192);
    const auto read = png->readRgb8((fixture + "input.png").c_str(), ColourView::packed(img.data(), 320, 192));
    ASSERT_TRUE(read.has_value()) << read.error().message();
    ASSERT_TRUE(c->seg.forward(ConstColourView::packed(img.data(), 320, 192)).has_value());
    const std::vector<char> b = readBytes(fixture + "logits.f32");
    const std::size_t count = static_cast<std::size_t>(card.classCount()) * static_cast<std::size_t>(card.output.width) *
                              static_cast<std::size_t>(card.output.height);
    ASSERT_EQ(b.size(), count * sizeof(float));
    ASSERT_EQ(c->seg.logits().total(), count);
    std::vector<float> ref(count);
    std::memcpy(ref.data(), b.data(), b.size());
    const float* ours = c->seg.logits().ptr<float>();
    float worst = 0.0f;
    for (std::size_t i = 0; i < count; ++i) worst = std::max(worst, std::abs(ours[i] - ref[i]));
    std::printf("demo-seg: max |logit difference| from PyTorch %.3g over %zu logits\n", static_cast<double>(worst),
                count);
    EXPECT_LE(worst, kLogitTolerance);
}

std::string hexOf(std::string_view bytes) {
    Sha256 h;
    h.update(bytes);
    return Sha256::toHex(h.finish()).data();
}

std::string loadError(const std::string& model) {
    auto seg = DnnSegmenter::load(model);
    EXPECT_FALSE(seg.has_value()) << model;
    return seg ? std::string() : std::string(seg.error().message());
}

TEST(DnnSegmenter, MismatchedModelsAreRefusedAtLoadNamingFileAndKey) {
    EXPECT_THAT(loadError(kData + "tiny_seg_two_classes.onnx"),
                HasSubstr("tiny_seg_two_classes.onnx: output [1, 2, 24, 32] does not match its card "
                          "(tests/data/dnn/tiny_seg_two_classes.card.toml: output.classes names 3"));
    EXPECT_THAT(loadError(kData + "tiny_seg_wrong_size.onnx"),
                HasSubstr("tiny_seg_wrong_size.onnx: output [1, 3, 48, 64] does not match its card"));
    test::TempDir dir;
    EXPECT_THAT(loadError(copyWithCard(dir, {{"width = 64", "width = 80"}})),
                HasSubstr("tiny_seg.onnx: output [1, 3, 24, 40] does not match its card"));
}

TEST(DnnSegmenter, MissingOrCorruptFilesAreRefusedAtLoad) {
    test::TempDir dir;
    EXPECT_THAT(loadError(dir.file("none.onnx")), HasSubstr("none.card.toml: cannot open the model card"));
    // The card without its model.
    std::string card = test::readFile(kData + "tiny_seg.card.toml");
    card.replace(card.find("tiny_seg.onnx"), 13, "lonely.onnx");
    test::writeTextFile(dir.file("lonely.card.toml"), card);
    EXPECT_THAT(loadError(dir.file("lonely.onnx")), HasSubstr("lonely.onnx: cannot open the model file"));
    // One byte changed: the sha256 check.
    test::TempDir d2;
    const std::string model = copyWithCard(d2, {});
    std::vector<char> bytes = readBytes(model);
    bytes[bytes.size() / 2] = static_cast<char>(bytes[bytes.size() / 2] ^ 0x10);
    std::ofstream(model, std::ios::binary | std::ios::trunc).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    EXPECT_THAT(loadError(model), HasSubstr("does not match the card"));
    // Garbage with a card that hashes it: OpenCV dnn's refusal.
    test::TempDir d3;
    const std::string junk = "this is not an ONNX protobuf";
    const std::string hex = hexOf(junk);
    const std::vector<char> real = readBytes(kModel);
    const std::string realHex = hexOf(std::string_view(real.data(), real.size()));
    const std::string junkModel =
        copyWithCard(d3, {{realHex, hex}, {"model = \"tiny_seg.onnx\"", "model = \"junk.onnx\""}}, "junk");
    test::writeTextFile(junkModel, junk);
    EXPECT_THAT(loadError(junkModel), HasSubstr("junk.onnx: not loadable by OpenCV dnn"));
    // The card names another model.
    test::TempDir d4;
    EXPECT_THAT(loadError(copyWithCard(d4, {}, "renamed")),
                HasSubstr("renamed.card.toml: model: names \"tiny_seg.onnx\", but the model is"));
    // A card error comes through with its line and key.
    test::TempDir d5;
    EXPECT_THAT(loadError(copyWithCard(d5, {{"resize = \"area\"", "resize = \"cubic\""}})),
                HasSubstr("tiny_seg.card.toml:14: input.resize: unknown value \"cubic\""));
}

}  // namespace
}  // namespace pickline::segmentation
