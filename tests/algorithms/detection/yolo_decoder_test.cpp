#include "algorithms/detection/yolo_decoder.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "algorithms/segmentation/dnn/net_input.hpp"
#include "tests/support/alloc_guard.hpp"

namespace pickline::detection {
namespace {

using ::testing::HasSubstr;

struct Decoder {
    Arena arena;
    YoloDecoder decoder;
    std::vector<Detection> storage;
    FixedVector<Detection> out;
};

std::unique_ptr<Decoder> makeDecoder(std::size_t rows, int classes, YoloDecoderParams params,
                                     std::size_t outCapacity = 1000) {
    auto arena = Arena::create(1 << 20);
    EXPECT_TRUE(arena.has_value());
    auto d = std::make_unique<Decoder>(Decoder{std::move(*arena), {}, std::vector<Detection>(outCapacity), {}});
    d->out = FixedVector<Detection>(std::span<Detection>(d->storage));
    const Status s = d->decoder.configure(rows, classes, params, d->arena);
    EXPECT_TRUE(s.has_value()) << (s ? "" : s.error().message());
    return d;
}

BoxMapping identity(int w, int h) { return BoxMapping::fromPlacement(w, h, w, h, 0, 0); }

// Boxes in a 200x200 input, clustered so that NMS has work; scores spread over [0, 1].
std::vector<float> randomOutput(std::size_t rows, int classes, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u01(0.0f, 1.0f);
    std::uniform_real_distribution<float> centre(40.0f, 160.0f);
    std::uniform_real_distribution<float> side(8.0f, 60.0f);
    const std::size_t stride = 5 + static_cast<std::size_t>(classes);
    std::vector<float> out(rows * stride);
    for (std::size_t r = 0; r < rows; ++r) {
        float* row = out.data() + r * stride;
        row[0] = centre(rng);
        row[1] = centre(rng);
        row[2] = side(rng);
        row[3] = side(rng);
        row[4] = u01(rng);
        for (int c = 0; c < classes; ++c) row[5 + c] = u01(rng);
    }
    return out;
}

// The textbook form, not the decoder's: repeatedly take the best remaining candidate and delete
// every remaining one of its class that overlaps it by more than the threshold.
std::vector<Detection> bruteForce(const std::vector<float>& out, std::size_t rows, int classes,
                                  const YoloDecoderParams& p) {
    struct C {
        float x0, y0, x1, y1, score;
        int cls;
        std::size_t row;
        bool alive;
    };
    std::vector<C> cands;
    const std::size_t stride = 5 + static_cast<std::size_t>(classes);
    for (std::size_t r = 0; r < rows; ++r) {
        const float* row = out.data() + r * stride;
        if (!(row[4] > p.confidence)) continue;
        int best = 0;
        for (int c = 1; c < classes; ++c) {
            if (row[5 + c] > row[5 + best]) best = c;
        }
        const float score = row[4] * row[5 + best];
        if (!(score > p.confidence)) continue;
        cands.push_back({row[0] - 0.5f * row[2], row[1] - 0.5f * row[3], row[0] + 0.5f * row[2],
                         row[1] + 0.5f * row[3], score, best, r, true});
    }
    std::vector<Detection> kept;
    while (kept.size() < p.maxDetections) {
        C* top = nullptr;
        for (C& c : cands) {
            if (c.alive && (top == nullptr || c.score > top->score || (c.score == top->score && c.row < top->row))) {
                top = &c;
            }
        }
        if (top == nullptr) break;
        top->alive = false;
        kept.push_back({top->x0, top->y0, top->x1, top->y1, top->score, top->cls});
        for (C& c : cands) {
            if (c.alive && c.cls == top->cls &&
                boxIou(top->x0, top->y0, top->x1, top->y1, c.x0, c.y0, c.x1, c.y1) > p.iou) {
                c.alive = false;
            }
        }
    }
    return kept;
}

TEST(YoloDecoder, EqualsABruteForceNmsOnRandomTensors) {
    const std::size_t rows = 600;
    for (int classes : {1, 3}) {
        for (unsigned seed = 1; seed <= 8; ++seed) {
            YoloDecoderParams p;
            p.iou = seed % 2 == 0 ? 0.45f : 0.3f;
            p.maxDetections = seed == 3 ? 7 : 300;
            auto d = makeDecoder(rows, classes, p);
            const std::vector<float> out = randomOutput(rows, classes, seed + 100u * static_cast<unsigned>(classes));
            auto stats = d->decoder.decode(out, identity(1000, 1000), d->out);
            ASSERT_TRUE(stats.has_value()) << stats.error().message();
            const std::vector<Detection> ref = bruteForce(out, rows, classes, p);
            ASSERT_EQ(d->out.size(), ref.size()) << "classes " << classes << " seed " << seed;
            EXPECT_EQ(stats->kept, ref.size());
            if (seed != 3) {  // seed 3 stops at 7 before any overlap
                EXPECT_GT(stats->suppressed, 0u);
            }
            for (std::size_t i = 0; i < ref.size(); ++i) {
                const Detection& a = d->out[i];
                const Detection& b = ref[i];
                EXPECT_EQ(a.x0_px, b.x0_px);
                EXPECT_EQ(a.y0_px, b.y0_px);
                EXPECT_EQ(a.x1_px, b.x1_px);
                EXPECT_EQ(a.y1_px, b.y1_px);
                EXPECT_EQ(a.score, b.score);
                EXPECT_EQ(a.classId, b.classId);
            }
            if (seed == 3) {
                EXPECT_EQ(d->out.size(), 7u);
                EXPECT_GT(stats->capped, 0u);
            }
        }
    }
}

TEST(YoloDecoder, ThresholdsAreStrictAndScoreIsObjectnessTimesBestClass) {
    YoloDecoderParams p;  // 0.25, 0.45
    auto d = makeDecoder(5, 2, p);
    const std::vector<float> out = {
        10, 10, 4, 4, 0.25f, 1.0f, 1.0f,    // objectness at the threshold: out
        30, 10, 4, 4, 0.5f, 0.5f, 0.5f,     // score 0.25: out
        50, 10, 4, 4, 0.8f, 0.5f, 0.5f,     // equal class scores: the first class
        70, 10, 4, 4, 0.9f, 0.2f, 0.6f,     // class 1, score 0.54
        90, 10, 4, 4, 0.9f, 0.9f, 0.1f,     // class 0, score 0.81
    };
    auto stats = d->decoder.decode(out, identity(100, 100), d->out);
    ASSERT_TRUE(stats.has_value());
    ASSERT_EQ(d->out.size(), 3u);
    EXPECT_FLOAT_EQ(d->out[0].score, 0.9f * 0.9f);
    EXPECT_EQ(d->out[0].classId, 0);
    EXPECT_FLOAT_EQ(d->out[1].score, 0.9f * 0.6f);
    EXPECT_EQ(d->out[1].classId, 1);
    EXPECT_FLOAT_EQ(d->out[2].score, 0.8f * 0.5f);
    EXPECT_EQ(d->out[2].classId, 0);
    EXPECT_FLOAT_EQ(d->out[2].x0_px, 48.0f);
    EXPECT_FLOAT_EQ(d->out[2].y1_px, 12.0f);
}

TEST(YoloDecoder, NmsIsPerClassAndKeepsOverlapsAtTheThreshold) {
    YoloDecoderParams p;
    p.iou = 0.5f;
    auto d = makeDecoder(4, 2, p);
    // Boxes 10 wide; a shift of 10/3 gives IoU exactly 0.5 (intersection 20/3 of 40/3 union).
    const std::vector<float> out = {
        20, 20, 10, 10, 0.9f, 0.9f, 0.0f,
        22, 20, 10, 10, 0.8f, 0.9f, 0.0f,  // same class, IoU 8/12 > 0.5: suppressed
        22, 20, 10, 10, 0.8f, 0.0f, 0.9f,  // other class: kept
        60, 20, 10, 10, 0.7f, 0.9f, 0.0f,  // no overlap: kept
    };
    auto stats = d->decoder.decode(out, identity(100, 100), d->out);
    ASSERT_TRUE(stats.has_value());
    EXPECT_EQ(d->out.size(), 3u);
    EXPECT_EQ(stats->suppressed, 1u);
    EXPECT_FLOAT_EQ(boxIou(0, 0, 10, 10, 5, 0, 15, 10), 1.0f / 3.0f);
    EXPECT_EQ(boxIou(0, 0, 0, 0, 0, 0, 0, 0), 0.0f);
}

TEST(YoloDecoder, NonFiniteRowsAreSkippedAndCounted) {
    auto d = makeDecoder(3, 1, YoloDecoderParams{});
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float inf = std::numeric_limits<float>::infinity();
    const std::vector<float> out = {
        nan, 10, 4, 4, 0.9f, 0.9f,
        30, 10, 4, 4, inf, 0.9f,
        50, 10, 4, 4, 0.9f, 0.9f,
    };
    auto stats = d->decoder.decode(out, identity(100, 100), d->out);
    ASSERT_TRUE(stats.has_value());
    EXPECT_EQ(d->out.size(), 1u);
    EXPECT_EQ(stats->nonFinite, 2u);
}

TEST(YoloDecoder, LetterboxedBoxesMapBackToColourPixelsAndAreClipped) {
    // 1280x720 into 640x640: scale 0.5, content 640x360 at top 140 (YOLOv5's letterbox).
    const segmentation::InputPlacement lb = segmentation::placeInput(1280, 720, 640, 640, true);
    EXPECT_EQ(lb.contentWidth, 640);
    EXPECT_EQ(lb.contentHeight, 360);
    EXPECT_EQ(lb.left, 0);
    EXPECT_EQ(lb.top, 140);
    // 640x480 into 320x320: content 320x240 at top 40; 100x75 into 64x64: 75 * 0.64 = 48 rows.
    const segmentation::InputPlacement a = segmentation::placeInput(640, 480, 320, 320, true);
    EXPECT_EQ(a.contentHeight, 240);
    EXPECT_EQ(a.top, 40);
    const segmentation::InputPlacement b = segmentation::placeInput(100, 75, 64, 64, true);
    EXPECT_EQ(b.contentWidth, 64);
    EXPECT_EQ(b.contentHeight, 48);
    EXPECT_EQ(b.top, 8);
    const segmentation::InputPlacement plain = segmentation::placeInput(1280, 720, 640, 640, false);
    EXPECT_EQ(plain.contentHeight, 640);
    EXPECT_EQ(plain.top, 0);

    auto d = makeDecoder(2, 1, YoloDecoderParams{});
    const std::vector<float> out = {
        320, 320, 100, 50, 0.9f, 0.9f,  // centre of the input = centre of the image
        630, 150, 40, 40, 0.8f, 0.9f,   // over the right edge and into the top border
    };
    const BoxMapping m = BoxMapping::fromPlacement(1280, 720, lb.contentWidth, lb.contentHeight, lb.left, lb.top);
    ASSERT_TRUE(d->decoder.decode(out, m, d->out).has_value());
    ASSERT_EQ(d->out.size(), 2u);
    EXPECT_FLOAT_EQ(d->out[0].x0_px, 540.0f);
    EXPECT_FLOAT_EQ(d->out[0].x1_px, 740.0f);
    EXPECT_FLOAT_EQ(d->out[0].y0_px, 310.0f);
    EXPECT_FLOAT_EQ(d->out[0].y1_px, 410.0f);
    EXPECT_FLOAT_EQ(d->out[1].x1_px, 1280.0f);  // clipped
    EXPECT_FLOAT_EQ(d->out[1].y0_px, 0.0f);
    EXPECT_FLOAT_EQ(d->out[1].y1_px, 60.0f);   // (170 - 140) * 2
    // Plain resize: x and y scale apart.
    const BoxMapping s = BoxMapping::fromPlacement(1280, 720, 640, 640, 0, 0);
    ASSERT_TRUE(d->decoder.decode(out, s, d->out).has_value());
    EXPECT_FLOAT_EQ(d->out[0].y0_px, 295.0f * 720.0f / 640.0f);
}

TEST(YoloDecoder, FullOutputListCapsAndWrongShapesAreErrors) {
    auto d = makeDecoder(600, 1, YoloDecoderParams{}, 4);
    const std::vector<float> out = randomOutput(600, 1, 9);
    auto stats = d->decoder.decode(out, identity(1000, 1000), d->out);
    ASSERT_TRUE(stats.has_value());
    EXPECT_EQ(d->out.size(), 4u);
    EXPECT_GT(stats->capped, 0u);
    auto wrong = d->decoder.decode(std::span<const float>(out.data(), out.size() - 1), identity(10, 10), d->out);
    ASSERT_FALSE(wrong.has_value());
    EXPECT_THAT(wrong.error().message(), HasSubstr("output of 3599 values, configured for 600 rows x 6"));

    Arena sizing = Arena::sizing();
    YoloDecoder bad;
    YoloDecoderParams p;
    p.iou = 0.0f;
    EXPECT_THAT(bad.configure(10, 1, p, sizing).error().message(), HasSubstr("iou 0 must be in (0, 1]"));
    p = {};
    p.confidence = 1.0f;
    EXPECT_THAT(bad.configure(10, 1, p, sizing).error().message(), HasSubstr("confidence 1 must be in [0, 1)"));
    EXPECT_THAT(bad.configure(10, 0, YoloDecoderParams{}, sizing).error().message(), HasSubstr("0 classes"));
    EXPECT_THAT(bad.configure(0, 1, YoloDecoderParams{}, sizing).error().message(), HasSubstr("0 rows"));
}

TEST(YoloDecoder, DecodeAllocatesNothing) {
    auto d = makeDecoder(600, 3, YoloDecoderParams{});
    const std::vector<float> out = randomOutput(600, 3, 4);
    ASSERT_TRUE(d->decoder.decode(out, identity(1000, 1000), d->out).has_value());
    test::AllocationGuard guard;
    for (int i = 0; i < 50; ++i) {
        auto s = d->decoder.decode(out, identity(1000, 1000), d->out);
        ASSERT_TRUE(s.has_value());
    }
    EXPECT_EQ(guard.total(), 0u);
}

}  // namespace
}  // namespace pickline::detection
