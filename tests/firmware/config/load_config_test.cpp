// loadConfig's file handling: every refusal keeps its errno and names the path; relative path
// keys resolve against the file's folder.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "tests/firmware/config/config_test_util.hpp"

namespace pickline {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

class LoadConfig : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir_ = fs::path(::testing::TempDir()) /
               (std::string("pickline_config_") + info->name() + "_" + std::to_string(::getpid()));
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override {
        std::error_code ignored;
        fs::permissions(dir_ / "locked.toml", fs::perms::owner_all, ignored);
        fs::remove_all(dir_, ignored);
    }
    std::string write(const std::string& name, const std::string& text) {
        const fs::path p = dir_ / name;
        fs::create_directories(p.parent_path());
        std::ofstream(p, std::ios::binary) << text;
        return p.string();
    }
    fs::path dir_;
};

TEST_F(LoadConfig, MissingFileKeepsErrno) {
    const std::string path = (dir_ / "absent.toml").string();
    const auto loaded = loadConfig(path.c_str());
    ASSERT_FALSE(loaded.has_value());
    EXPECT_EQ(loaded.error().code(), ErrorCode::kNotFound);
    EXPECT_EQ(loaded.error().savedErrno(), ENOENT);
    EXPECT_THAT(loaded.error().message(), HasSubstr(path + ": cannot open configuration"));
    EXPECT_THAT(loaded.error().message(), HasSubstr("No such file or directory"));
}

TEST_F(LoadConfig, NoPermissionKeepsErrno) {
    const std::string path = write("locked.toml", "[camera]\nsource = \"v4l2\"\n");
    ASSERT_EQ(::chmod(path.c_str(), 0), 0);
    if (::geteuid() == 0) {
        GTEST_SKIP() << "running as root: file permissions do not stop reading";
    }
    const auto loaded = loadConfig(path.c_str());
    ASSERT_FALSE(loaded.has_value());
    EXPECT_EQ(loaded.error().code(), ErrorCode::kIo);
    EXPECT_EQ(loaded.error().savedErrno(), EACCES);
    EXPECT_THAT(loaded.error().message(), HasSubstr("Permission denied"));
}

TEST_F(LoadConfig, PathThroughAFileKeepsErrno) {
    // Unreadable even for root: a path that treats a file as a folder.
    const std::string file = write("plain.toml", "[camera]\n");
    const std::string path = file + "/pickline.toml";
    const auto loaded = loadConfig(path.c_str());
    ASSERT_FALSE(loaded.has_value());
    EXPECT_EQ(loaded.error().code(), ErrorCode::kIo);
    EXPECT_EQ(loaded.error().savedErrno(), ENOTDIR);
    EXPECT_THAT(loaded.error().message(), HasSubstr(path + ": cannot open configuration"));
}

TEST_F(LoadConfig, DirectoryIsRefused) {
    const std::string path = dir_.string();
    const auto loaded = loadConfig(path.c_str());
    ASSERT_FALSE(loaded.has_value());
    EXPECT_EQ(loaded.error().code(), ErrorCode::kIo);
    EXPECT_EQ(loaded.error().savedErrno(), EISDIR);
    EXPECT_THAT(loaded.error().message(),
                HasSubstr(path + ": is a directory; give the configuration file itself"));
}

TEST_F(LoadConfig, FifoIsRefusedWithoutBlocking) {
    const std::string path = (dir_ / "pipe.toml").string();
    ASSERT_EQ(::mkfifo(path.c_str(), 0600), 0) << std::strerror(errno);
    const auto loaded = loadConfig(path.c_str());
    ASSERT_FALSE(loaded.has_value());
    EXPECT_EQ(loaded.error().code(), ErrorCode::kIo);
    EXPECT_THAT(loaded.error().message(), HasSubstr(path + ": is a FIFO"));
}

TEST_F(LoadConfig, CharacterDeviceIsRefused) {
    const auto loaded = loadConfig("/dev/null");
    ASSERT_FALSE(loaded.has_value());
    EXPECT_THAT(loaded.error().message(), HasSubstr("/dev/null: is a character device"));
}

TEST_F(LoadConfig, EmptyPathIsRefused) {
    const auto loaded = loadConfig("");
    ASSERT_FALSE(loaded.has_value());
    EXPECT_EQ(loaded.error().code(), ErrorCode::kInvalidArgument);
}

TEST_F(LoadConfig, EmptyFileNamesThePath) {
    const std::string path = write("empty.toml", "");
    const auto loaded = loadConfig(path.c_str());
    ASSERT_FALSE(loaded.has_value());
    EXPECT_THAT(loaded.error().message(), HasSubstr(path + ": empty file (0 bytes"));
}

TEST_F(LoadConfig, BinaryFileIsRefused) {
    std::string png("\x89PNG\r\n\x1a\n\0\0\0\rIHDR", 16);
    const std::string path = write("image.toml", png);
    const auto loaded = loadConfig(path.c_str());
    ASSERT_FALSE(loaded.has_value());
    EXPECT_EQ(loaded.error().code(), ErrorCode::kParse);
    EXPECT_THAT(loaded.error().message(), HasSubstr(path + ":2: binary data (byte 0x1a"));
}

TEST_F(LoadConfig, MessagesCarryPathAndLine) {
    const std::string path = write("bad.toml", "[camera]\n\n\nframe_timeout_ms = 0\n");
    const auto loaded = loadConfig(path.c_str());
    ASSERT_FALSE(loaded.has_value());
    EXPECT_THAT(loaded.error().message(),
                HasSubstr(path + ":4: camera.frame_timeout_ms = 0 ms is out of range"));
}

TEST_F(LoadConfig, RelativePathsResolveAgainstTheFilesFolder) {
    const std::string path = write("board/x/pickline.toml",
                                   "[camera]\n"
                                   "replay_dir = \"../../scenes/one\"\n"
                                   "[pipeline]\n"
                                   "model_path = \"/opt/models/m.onnx\"\n"
                                   "[output]\n"
                                   "targets_out = \"out/targets.jsonl\"\n"
                                   "profile_out = \"\"\n");
    const auto loaded = loadConfig(path.c_str());
    ASSERT_TRUE(loaded.has_value()) << loaded.error().message();
    EXPECT_EQ(loaded->camera.replayDir, (dir_ / "scenes/one").string());
    EXPECT_EQ(loaded->pipeline.modelPath, "/opt/models/m.onnx");
    EXPECT_EQ(loaded->output.targetsOut, (dir_ / "board/x/out/targets.jsonl").string());
    EXPECT_EQ(loaded->output.profileOut, "");
    EXPECT_EQ(loaded->sourceName, path);
}

TEST_F(LoadConfig, FileInWorkingDirectoryKeepsRelativePaths) {
    write("here.toml", "[camera]\nreplay_dir = \"scenes/one\"\n");
    const fs::path before = fs::current_path();
    fs::current_path(dir_);
    const auto loaded = loadConfig("here.toml");
    fs::current_path(before);
    ASSERT_TRUE(loaded.has_value()) << loaded.error().message();
    EXPECT_EQ(loaded->camera.replayDir, "scenes/one");
}

TEST(ParseConfigPaths, ParseConfigKeepsPathsUnlessGivenAFolder) {
    const char* text = "[camera]\nreplay_dir = \"scenes/one\"\n";
    const auto asWritten = parseConfig(text, "t.toml");
    ASSERT_TRUE(asWritten.has_value());
    EXPECT_EQ(asWritten->camera.replayDir, "scenes/one");
    ParseOptions options;
    options.baseDir = "/etc/pickline";
    const auto resolved = parseConfig(text, "t.toml", options);
    ASSERT_TRUE(resolved.has_value());
    EXPECT_EQ(resolved->camera.replayDir, "/etc/pickline/scenes/one");
}

}  // namespace
}  // namespace pickline
