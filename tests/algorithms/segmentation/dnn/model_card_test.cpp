#include "algorithms/segmentation/dnn/model_card.hpp"

#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "algorithms/core/labels.hpp"

namespace pickline::segmentation {
namespace {

using ::testing::HasSubstr;

// The format's example card (docs/models.md), with thresholds.
const std::string kCard = R"(card = 1
kind = "segmentation"
model = "demo-seg.onnx"
sha256 = "9F2C000000000000000000000000000000000000000000000000000000000abc"

[input]
width = 320
height = 192
channel_order = "bgr"
scale = 0.00392156862745098
mean = [0.485, 0.456, 0.406]
std = [0.229, 0.224, 0.225]
resize = "linear"
layout = "nchw"

[output]
layout = "nchw"
width = 160
height = 96
classes = ["background", "twig", "fruit"]
decision = "threshold"
thresholds = [0.0, 0.5, 0.4]

[provenance]   # informational
trained_on = "generated scenes: litchi, guava, citrus"
command = "tools/segtrain/train.py --seed 1"
seed = 1
)";

// kCard with the first occurrence of `from` replaced by `to`.
std::string edited(const std::string& from, const std::string& to) {
    std::string s = kCard;
    const std::size_t at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) s.replace(at, from.size(), to);
    return s;
}

std::string errorOf(const std::string& text) {
    auto card = parseModelCard(text, "m.card.toml");
    EXPECT_FALSE(card.has_value()) << text;
    return card ? std::string() : std::string(card.error().message());
}

TEST(ModelCard, ValidCardGivesEveryField) {
    auto card = parseModelCard(kCard, "m.card.toml");
    ASSERT_TRUE(card.has_value()) << card.error().message();
    EXPECT_EQ(card->model, "demo-seg.onnx");
    EXPECT_EQ(card->sha256, "9f2c000000000000000000000000000000000000000000000000000000000abc");
    EXPECT_EQ(card->input.width, 320);
    EXPECT_EQ(card->input.height, 192);
    EXPECT_EQ(card->input.channelOrder, ChannelOrder::kBgr);
    EXPECT_DOUBLE_EQ(card->input.scale, 1.0 / 255.0);
    EXPECT_DOUBLE_EQ(card->input.mean[1], 0.456);
    EXPECT_DOUBLE_EQ(card->input.stdDev[2], 0.225);
    EXPECT_EQ(card->input.resize, ResizeKind::kLinear);
    EXPECT_EQ(card->output.width, 160);
    EXPECT_EQ(card->output.height, 96);
    ASSERT_EQ(card->classCount(), 3);
    EXPECT_EQ(card->output.labels[0], kLabelBackground);
    EXPECT_EQ(card->output.labels[1], kLabelTwig);
    EXPECT_EQ(card->output.labels[2], kLabelFruit);
    EXPECT_EQ(card->output.decision, DecisionKind::kThreshold);
    ASSERT_EQ(card->output.thresholds.size(), 3u);
    EXPECT_DOUBLE_EQ(card->output.thresholds[2], 0.4);
    EXPECT_EQ(card->provenance.trainedOn, "generated scenes: litchi, guava, citrus");
    EXPECT_TRUE(card->provenance.hasSeed);
    EXPECT_EQ(card->provenance.seed, 1);
    const std::string text = describeModelCard(*card, "  ");
    EXPECT_THAT(text, HasSubstr("demo-seg.onnx"));
    EXPECT_THAT(text, HasSubstr("input 320x192 bgr"));
    EXPECT_THAT(text, HasSubstr("classes [background > 0, twig > 0.5, fruit > 0.4], threshold"));
    EXPECT_THAT(text, HasSubstr("trained on: generated scenes"));
}

TEST(ModelCard, ProvenanceIsOptionalAndArgmaxTakesNoThresholds) {
    std::string s = edited("decision = \"threshold\"\nthresholds = [0.0, 0.5, 0.4]\n", "decision = \"argmax\"\n");
    s = s.substr(0, s.find("[provenance]"));
    auto card = parseModelCard(s, "m.card.toml");
    ASSERT_TRUE(card.has_value()) << card.error().message();
    EXPECT_EQ(card->output.decision, DecisionKind::kArgmax);
    EXPECT_TRUE(card->output.thresholds.empty());
    EXPECT_FALSE(card->provenance.hasSeed);
    EXPECT_THAT(describeModelCard(*card, ""), ::testing::Not(HasSubstr("trained on")));
}

struct BadCard {
    std::string text;
    const char* expect;  // in the message, beside the file name
};

TEST(ModelCard, EachKindOfBadCardIsRefusedNamingFileLineAndKey) {
    const BadCard cases[] = {
        {"", "m.card.toml:1: card: missing"},
        {"card = 1\nkind = \"segmentation\"\n[input\n", "m.card.toml:3: malformed TOML"},
        {edited("card = 1", "card = 2"), "m.card.toml:1: card: unknown card format version; this pickline reads card = 1"},
        {edited("card = 1", "card = \"1\""), "card: unknown card format version"},
        {edited("kind = \"segmentation\"", "kind = \"tracking\""), "m.card.toml:2: kind: unknown value \"tracking\"; one of segmentation, detection"},
        {edited("kind = \"segmentation\"", "kind = \"detection\""), "m.card.toml:17: output.layout: \"nchw\" is not a layout of kind = \"detection\""},
        {edited("model = \"demo-seg.onnx\"", "model = \"../x/demo-seg.onnx\""), "m.card.toml:3: model: must be the model's file name"},
        {edited("model = \"demo-seg.onnx\"\n", ""), "model: missing (required)"},
        {edited("sha256 = \"9F2C", "sha256 = \"9G2C"), "m.card.toml:4: sha256: must be 64 hex digits"},
        {edited("000abc\"", "000abcd\""), "sha256: must be 64 hex digits"},
        {edited("sha256", "sha265"), "m.card.toml:4: sha265: unknown key; a model card has: card, kind, model, sha256, input"},
        {edited("width = 320", "width = 0"), "m.card.toml:7: input.width: 0 is outside 1..4096"},
        {edited("height = 192", "height = 192.5"), "input.height: must be an integer"},
        {edited("channel_order = \"bgr\"", "channel_order = \"rgba\""), "input.channel_order: unknown value \"rgba\"; one of rgb, bgr"},
        {edited("scale = 0.00392156862745098", "scale = -1.0"), "input.scale: must be a finite number above 0"},
        {edited("scale = 0.00392156862745098", "scale = nan"), "input.scale: must be a finite number above 0"},
        {edited("mean = [0.485, 0.456, 0.406]", "mean = [0.485, 0.456]"), "input.mean: must be an array of 3 numbers"},
        {edited("std = [0.229, 0.224, 0.225]", "std = [0.229, 0.0, 0.225]"), "input.std: element 1 must be a finite number above 0"},
        {edited("resize = \"linear\"", "resize = \"cubic\""), "input.resize: unknown value \"cubic\"; one of area, linear, nearest"},
        {edited("layout = \"nchw\"", "layout = \"nhwc\""), "m.card.toml:14: input.layout: unknown value \"nhwc\""},
        {edited("resize = \"linear\"\n", "resize = \"linear\"\nmean_rgb = 1\n"), "input.mean_rgb: unknown key; [input] has: width, height, channel_order"},
        {edited("[output]", "[outputs]"), "outputs: unknown key"},
        {edited("[input]\n", "[inputs]\n"), "inputs: unknown key"},
        {edited("\"background\", \"twig\", \"fruit\"", "\"background\", \"stem\", \"fruit\""),
         "output.classes: unknown class 'stem'; known: background, fruit, twig, leaf"},
        {edited("\"background\", \"twig\", \"fruit\"", "\"background\", \"twig\", \"twig\""), "class 'twig' is named twice"},
        {edited("[\"background\", \"twig\", \"fruit\"]", "[]"), "output.classes: must be an array of 1 to 6 class names"},
        {edited("[\"background\", \"twig\", \"fruit\"]", "\"fruit\""), "output.classes: must be an array"},
        {edited("decision = \"threshold\"", "decision = \"argmax\""), "output.thresholds: only with decision = \"threshold\""},
        {edited("thresholds = [0.0, 0.5, 0.4]\n", ""), "output.thresholds: missing: decision = \"threshold\" needs one per class"},
        {edited("thresholds = [0.0, 0.5, 0.4]", "thresholds = [0.0, 0.5]"), "output.thresholds: must be an array of 3 numbers"},
        {edited("thresholds = [0.0, 0.5, 0.4]", "thresholds = [0.0, 1.5, 0.4]"), "output.thresholds: element 1 must be a probability"},
        {edited("seed = 1", "seed = \"one\""), "provenance.seed: must be an integer"},
        {edited("seed = 1", "iou = 0.8"), "provenance.iou: unknown key"},
        {"output = 3\n" + kCard.substr(0, kCard.find("[output]")), "m.card.toml:1: output: must be a section [output]"},
        {edited("trained_on = \"generated", "trained_on = \"g\xc3\xa9n\xc3\xa9rated"), "m.card.toml:25: byte 0xc3 outside a comment"},
        {edited("card = 1", "card = 1\x01"), "m.card.toml:1: binary data (byte 0x01 at offset 8)"},
        {kCard.substr(0, kCard.find("[output]")), "m.card.toml: missing section [output] (required)"},
        {std::string(70000, '#'), "too large for a model card"},
    };
    for (const BadCard& c : cases) {
        const std::string message = errorOf(c.text);
        EXPECT_THAT(message, HasSubstr(c.expect)) << c.text;
        EXPECT_THAT(message, HasSubstr("m.card.toml")) << c.text;
    }
}

// The detector's card (docs/models.md): [input] as a segmentation card, [output] of layout yolov5.
const std::string kDetectionCard = R"(card = 1
kind = "detection"
model = "demo-det.onnx"
sha256 = "9f2c000000000000000000000000000000000000000000000000000000000abc"

[input]
width = 640
height = 640
channel_order = "rgb"
scale = 0.00392156862745098
mean = [0.0, 0.0, 0.0]
std = [1.0, 1.0, 1.0]
resize = "linear"
layout = "nchw"

[output]
layout = "yolov5"
classes = ["litchi"]
rows = 25200
letterbox = true
confidence = 0.25
iou = 0.45
)";

std::string editedDetection(const std::string& from, const std::string& to) {
    std::string s = kDetectionCard;
    const std::size_t at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) s.replace(at, from.size(), to);
    return s;
}

TEST(ModelCard, DetectionCardGivesItsOutputSection) {
    auto card = parseModelCard(kDetectionCard, "d.card.toml");
    ASSERT_TRUE(card.has_value()) << card.error().message();
    EXPECT_EQ(card->kind, ModelKind::kDetection);
    EXPECT_EQ(card->input.width, 640);
    ASSERT_EQ(card->classCount(), 1);
    EXPECT_EQ(card->detection.classes[0], "litchi");
    EXPECT_EQ(card->detection.rows, 25200);
    EXPECT_TRUE(card->detection.letterbox);
    EXPECT_DOUBLE_EQ(card->detection.confidence, 0.25);
    EXPECT_DOUBLE_EQ(card->detection.iou, 0.45);
    EXPECT_THAT(describeModelCard(*card, ""), HasSubstr("model card 1 (detection): demo-det.onnx"));
    EXPECT_THAT(describeModelCard(*card, ""),
                HasSubstr("output yolov5 [1, 25200, 6], classes [litchi], letterbox, confidence > 0.25, iou > 0.45"));
    EXPECT_TRUE(requireKind(*card, ModelKind::kDetection, "d.card.toml").has_value());
    const Status wrong = requireKind(*card, ModelKind::kSegmentation, "d.card.toml");
    ASSERT_FALSE(wrong.has_value());
    EXPECT_THAT(wrong.error().message(), HasSubstr("d.card.toml: kind: \"detection\", but this model is used as a "
                                                   "segmentation model"));
    auto plain = parseModelCard(editedDetection("letterbox = true", "letterbox = false"), "d.card.toml");
    ASSERT_TRUE(plain.has_value());
    EXPECT_FALSE(plain->detection.letterbox);
}

TEST(ModelCard, EachKindOfBadDetectionCardIsRefusedNamingLineAndKey) {
    const BadCard cases[] = {
        {editedDetection("layout = \"yolov5\"", "layout = \"nchw\""),
         "d.card.toml:17: output.layout: \"nchw\" is not a layout of kind = \"detection\""},
        {editedDetection("layout = \"yolov5\"", "layout = \"yolov8\""), "output.layout: unknown value \"yolov8\""},
        {editedDetection("[\"litchi\"]", "[]"), "output.classes: must be an array of 1 to 1024 class names"},
        {editedDetection("[\"litchi\"]", "[\"litchi\", \"litchi\"]"), "class 'litchi' is named twice"},
        {editedDetection("[\"litchi\"]", "[\"\"]"), "output.classes: must hold non-empty strings only"},
        {editedDetection("rows = 25200", "rows = 0"), "d.card.toml:19: output.rows: 0 is outside 1..1048576"},
        {editedDetection("rows = 25200\n", ""), "output.rows: missing (required)"},
        {editedDetection("letterbox = true", "letterbox = 1"), "output.letterbox: must be true"},
        {editedDetection("confidence = 0.25", "confidence = 1.0"), "output.confidence: must be a number in [0, 1)"},
        {editedDetection("iou = 0.45", "iou = 0"), "output.iou: must be a number in (0, 1]"},
        {editedDetection("iou = 0.45\n", ""), "output.iou: missing (required)"},
        {editedDetection("iou = 0.45", "iou = 0.45\nwidth = 80"), "output.width: unknown key; [output] has: layout, "
                                                                    "classes, rows, letterbox, confidence, iou"},
    };
    for (const BadCard& c : cases) {
        auto card = parseModelCard(c.text, "d.card.toml");
        ASSERT_FALSE(card.has_value()) << c.text;
        EXPECT_THAT(card.error().message(), HasSubstr(c.expect)) << c.text;
    }
}

TEST(ModelCard, UtfEightInCommentsIsAccepted) {
    auto card = parseModelCard("# demo – model\n" + edited("[provenance]", "[provenance]  # “generated”"), "m.card.toml");
    EXPECT_TRUE(card.has_value()) << card.error().message();
}

TEST(ModelCard, CardPathIsTheModelsWithCardToml) {
    EXPECT_EQ(modelCardPath("models/seg/demo-seg.onnx"), "models/seg/demo-seg.card.toml");
    EXPECT_EQ(modelCardPath("demo.onnx"), "demo.card.toml");
    EXPECT_EQ(modelCardPath("/opt/m.v2/model"), "/opt/m.v2/model.card.toml");
    EXPECT_EQ(folderOf("/opt/m.v2/model.onnx"), "/opt/m.v2/");
    EXPECT_EQ(folderOf("model.onnx"), "");
}

TEST(ModelCard, MissingCardFileIsNamed) {
    auto card = readModelCard("/nonexistent/x.card.toml");
    ASSERT_FALSE(card.has_value());
    EXPECT_THAT(card.error().message(), HasSubstr("/nonexistent/x.card.toml: cannot open the model card"));
}

}  // namespace
}  // namespace pickline::segmentation
