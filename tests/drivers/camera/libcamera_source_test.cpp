// The libcamera source where no CSI camera is attached (this host, CI): configure() fails with
// "no camera found" instead of waiting or crashing. Skipped where a media controller exists.
#include "drivers/camera/libcamera_source.hpp"

#include <filesystem>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace pickline {
namespace {

bool anyMediaDevice() {
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator("/dev", ec)) {
        if (entry.path().filename().string().starts_with("media")) return true;
    }
    return false;
}

TEST(LibcameraSource, NoCameraFound) {
    if (anyMediaDevice()) GTEST_SKIP() << "a /dev/media* device exists: a camera may be attached";
    LibcameraSource source(LibcameraOptions{});
    EXPECT_THAT(source.description(), ::testing::HasSubstr("libcamera (first camera) RGB888 1280x720"));
    Arena arena = Arena::sizing();
    const auto format = source.configure(arena);
    ASSERT_FALSE(format.has_value());
    EXPECT_EQ(format.error().code(), ErrorCode::kNotFound);
    EXPECT_THAT(format.error().message(), ::testing::HasSubstr("libcamera: no camera found"));
}

}  // namespace
}  // namespace pickline
