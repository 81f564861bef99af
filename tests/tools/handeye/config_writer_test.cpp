#include "tools/handeye/config_writer.hpp"

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "firmware/config/config.hpp"
#include "tests/support/files.hpp"
#include "tests/tools/handeye/temp_dir.hpp"

namespace pickline::handeye {
namespace {

using ::pickline::test::readFile;

std::vector<std::string> linesOf(const std::string& text) {
    std::vector<std::string> lines;
    std::stringstream s(text);
    for (std::string line; std::getline(s, line);) lines.push_back(line);
    return lines;
}

const QuaternionPose kPose{0.5, 0.5, -0.5, 0.5, 12.5, -40.25, 97.0};

bool isHandEyeKeyLine(const std::string& line) {
    for (const char* key : {"to ", "qw ", "qx ", "qy ", "qz ", "x_mm ", "y_mm ", "z_mm "}) {
        if (line.rfind(key, 0) == 0) return true;
    }
    return false;
}

TEST(ConfigWriter, ChangesOnlyTheHandEyeKeysOfTheBoardConfiguration) {
    const std::string original = readFile("board/generic-aarch64/pickline.toml");
    ASSERT_FALSE(original.empty()) << "tests run from the source root";
    auto rewritten = rewriteHandEye(original, kPose);
    ASSERT_TRUE(rewritten.has_value()) << rewritten.error().message();
    const std::vector<std::string> before = linesOf(original);
    const std::vector<std::string> after = linesOf(*rewritten);
    ASSERT_EQ(before.size(), after.size());
    bool inHandEye = false;
    int changed = 0;
    for (std::size_t i = 0; i < before.size(); ++i) {
        if (!before[i].empty() && before[i].front() == '[')
            inHandEye = before[i].rfind("[hand_eye]", 0) == 0;
        if (before[i] == after[i]) continue;
        ++changed;
        EXPECT_TRUE(inHandEye && isHandEyeKeyLine(before[i]))
            << "line " << i + 1 << " changed: " << before[i];
        // A comment on the line stays.
        const std::size_t hash = before[i].find('#');
        if (hash != std::string::npos) {
            EXPECT_NE(after[i].find(before[i].substr(hash)), std::string::npos) << after[i];
        }
    }
    EXPECT_EQ(changed, 8);  // to, qw, qx, qy, qz, x_mm, y_mm, z_mm

    // The firmware reads back exactly what was written.
    auto config = parseConfig(*rewritten, "rewritten.toml");
    ASSERT_TRUE(config.has_value()) << config.error().message();
    ASSERT_TRUE(validateConfig(*config).has_value());
    EXPECT_EQ(config->handEye.to, HandEyeKind::kFlange);
    EXPECT_DOUBLE_EQ(config->handEye.qw, 0.5);
    EXPECT_DOUBLE_EQ(config->handEye.qy, -0.5);
    EXPECT_DOUBLE_EQ(config->handEye.x_mm, 12.5);
    EXPECT_DOUBLE_EQ(config->handEye.y_mm, -40.25);
    EXPECT_DOUBLE_EQ(config->handEye.z_mm, 97.0);
}

TEST(ConfigWriter, AppendsTheSectionWhenTheFileHasNone) {
    const std::string original = readFile("board/host-replay/pickline.toml");
    ASSERT_FALSE(original.empty());
    auto rewritten = rewriteHandEye(original, kPose);
    ASSERT_TRUE(rewritten.has_value());
    EXPECT_EQ(rewritten->substr(0, original.size()), original);
    std::string appended = "\n";
    appended += handEyeBlock(kPose);
    EXPECT_EQ(rewritten->substr(original.size()), appended);
    auto config = parseConfig(*rewritten, "rewritten.toml");
    ASSERT_TRUE(config.has_value()) << config.error().message();
    EXPECT_EQ(config->handEye.to, HandEyeKind::kFlange);
    EXPECT_DOUBLE_EQ(config->handEye.z_mm, 97.0);
}

TEST(ConfigWriter, AddsMissingKeysInsideTheSectionAndKeepsWhatFollows) {
    const std::string original =
        "[camera]\nsource = \"replay\"\n\n[hand_eye]\nto = \"base\"   # where\nx_mm = "
        "3.0\n\n[trigger]\nmode = \"free_run\"\r\n";
    auto rewritten = rewriteHandEye(original, kPose);
    ASSERT_TRUE(rewritten.has_value());
    EXPECT_EQ(
        *rewritten,
        "[camera]\nsource = \"replay\"\n\n[hand_eye]\nto = \"flange\" # where\nx_mm = 12.500000\n"
        "qw = 0.500000000000\nqx = 0.500000000000\nqy = -0.500000000000\nqz = 0.500000000000\n"
        "y_mm = -40.250000\nz_mm = 97.000000\n\n[trigger]\nmode = \"free_run\"\r\n");
}

TEST(ConfigWriter, RefusesAFileTheParserWouldRefuse) {
    EXPECT_FALSE(rewriteHandEye("[hand_eye]\nqw = 1.0\n[hand_eye]\n", kPose).has_value());
    EXPECT_FALSE(rewriteHandEye("[hand_eye]\nqw = 1.0\nqw = 1.0\n", kPose).has_value());
}

TEST(ConfigWriter, RewritesAFileInPlace) {
    test::TempDir dir;
    const std::string path = dir.path("pickline.toml");
    std::ofstream(path) << "[hand_eye]\nto = \"none\"\n";
    ASSERT_TRUE(rewriteHandEyeFile(path, kPose).has_value());
    EXPECT_EQ(readFile(path), handEyeBlock(kPose));
    EXPECT_FALSE(rewriteHandEyeFile(dir.path("absent.toml"), kPose).has_value());
}

}  // namespace
}  // namespace pickline::handeye
