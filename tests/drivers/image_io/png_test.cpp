#include "drivers/image_io/png.hpp"

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/alloc_guard.hpp"

namespace pickline {
namespace {

class PngTest : public ::testing::Test {
protected:
    void SetUp() override {
        char tmpl[] = "/tmp/pickline-png-XXXXXX";
        ASSERT_NE(::mkdtemp(tmpl), nullptr);
        dir_ = tmpl;
        auto a = Arena::create(8u << 20);
        ASSERT_TRUE(a);
        arena_ = std::make_unique<Arena>(std::move(*a));
        auto r = PngReader::create(*arena_, 4u << 20, PngReader::scratchBytesFor(1920));
        ASSERT_TRUE(r) << r.error().message();
        reader_ = *r;
    }
    void TearDown() override { std::system(("rm -rf " + dir_).c_str()); }
    std::string path(const char* name) const { return dir_ + "/" + name; }

    std::string dir_;
    std::unique_ptr<Arena> arena_;
    PngReader reader_;
};

TEST_F(PngTest, Grey16RoundTripIsExactAndAllocationFree) {
    const int w = 64, h = 48;
    std::vector<std::uint16_t> depth(w * h);
    for (int i = 0; i < w * h; ++i) depth[static_cast<std::size_t>(i)] = static_cast<std::uint16_t>(i * 37 % 65536);
    const std::string p = path("d.png");
    ASSERT_TRUE(writePngGrey16(p.c_str(), ConstGrey16View::packed(depth.data(), w, h)));
    std::vector<std::uint16_t> back(w * h);
    // Warm-up once, then prove the per-frame read never touches the heap.
    ASSERT_TRUE(reader_.readGrey16(p.c_str(), Grey16View::packed(back.data(), w, h)));
    test::AllocationGuard guard;
    for (int i = 0; i < 5; ++i) {
        auto s = reader_.readGrey16(p.c_str(), Grey16View::packed(back.data(), w, h));
        ASSERT_TRUE(s) << s.error().message();
    }
    EXPECT_EQ(guard.total(), 0u);
    EXPECT_EQ(back, depth);
}

TEST_F(PngTest, Rgb8AndGrey8RoundTrip) {
    const int w = 31, h = 17;
    std::vector<Rgb8> rgb(w * h);
    std::vector<std::uint8_t> grey(w * h);
    for (int i = 0; i < w * h; ++i) {
        rgb[static_cast<std::size_t>(i)] = {static_cast<std::uint8_t>(i), static_cast<std::uint8_t>(i * 3), static_cast<std::uint8_t>(255 - i)};
        grey[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(i % 6);
    }
    ASSERT_TRUE(writePngRgb8(path("c.png").c_str(), ConstColourView::packed(rgb.data(), w, h)));
    ASSERT_TRUE(writePngGrey8(path("l.png").c_str(), ConstLabelView::packed(grey.data(), w, h)));
    std::vector<Rgb8> rgbBack(w * h);
    std::vector<std::uint8_t> greyBack(w * h);
    ASSERT_TRUE(reader_.readRgb8(path("c.png").c_str(), ColourView::packed(rgbBack.data(), w, h)));
    ASSERT_TRUE(reader_.readGrey8(path("l.png").c_str(), LabelView::packed(greyBack.data(), w, h)));
    EXPECT_EQ(rgbBack, rgb);
    EXPECT_EQ(greyBack, grey);
    auto info = reader_.inspect(path("c.png").c_str());
    ASSERT_TRUE(info);
    EXPECT_EQ(info->width, w);
    EXPECT_EQ(info->bitDepth, 8);
}

TEST_F(PngTest, WrongSizeAndWrongFormatAreNamed) {
    std::vector<std::uint8_t> grey(20 * 10, 1);
    ASSERT_TRUE(writePngGrey8(path("l.png").c_str(), ConstLabelView::packed(grey.data(), 20, 10)));
    std::vector<std::uint16_t> out(20 * 10);
    auto wrongFormat = reader_.readGrey16(path("l.png").c_str(), Grey16View::packed(out.data(), 20, 10));
    ASSERT_FALSE(wrongFormat);
    EXPECT_NE(std::string(wrongFormat.error().message()).find("16-bit grey expected, got 8-bit grey"), std::string::npos)
        << wrongFormat.error().message();
    std::vector<std::uint8_t> small(10 * 10);
    auto wrongSize = reader_.readGrey8(path("l.png").c_str(), LabelView::packed(small.data(), 10, 10));
    ASSERT_FALSE(wrongSize);
    EXPECT_NE(std::string(wrongSize.error().message()).find("10x10 expected, got 20x10"), std::string::npos);
}

TEST_F(PngTest, MissingTruncatedAndGarbageFilesAreErrors) {
    std::vector<std::uint8_t> px(40 * 40);
    auto view = LabelView::packed(px.data(), 40, 40);
    auto missing = reader_.readGrey8(path("none.png").c_str(), view);
    ASSERT_FALSE(missing);
    EXPECT_EQ(missing.error().code(), ErrorCode::kNotFound);

    std::vector<std::uint8_t> noise(40 * 40);
    for (std::size_t i = 0; i < noise.size(); ++i) noise[i] = static_cast<std::uint8_t>(i * 7919 % 251);
    ASSERT_TRUE(writePngGrey8(path("ok.png").c_str(), ConstLabelView::packed(noise.data(), 40, 40)));
    std::ifstream in(path("ok.png"), std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    for (std::size_t cut : {std::size_t{8}, std::size_t{40}, bytes.size() / 2, bytes.size() - 5}) {
        std::ofstream(path("cut.png"), std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(cut));
        EXPECT_FALSE(reader_.readGrey8(path("cut.png").c_str(), view)) << "cut at " << cut;
    }
    std::string garbage = bytes;
    for (std::size_t i = 60; i < garbage.size() - 20; i += 3) garbage[i] = static_cast<char>(garbage[i] ^ 0x5a);
    std::ofstream(path("bad.png"), std::ios::binary).write(garbage.data(), static_cast<std::streamsize>(garbage.size()));
    EXPECT_FALSE(reader_.readGrey8(path("bad.png").c_str(), view));
    std::ofstream(path("text.png")) << "this is not a png";
    EXPECT_FALSE(reader_.readGrey8(path("text.png").c_str(), view));
}

TEST_F(PngTest, FileLargerThanBufferIsACapacityError) {
    auto a = Arena::create(1u << 20);
    ASSERT_TRUE(a);
    auto tiny = PngReader::create(*a, 64, PngReader::scratchBytesFor(64));
    ASSERT_TRUE(tiny);
    std::vector<std::uint16_t> d(64 * 64, 1000);
    for (std::size_t i = 0; i < d.size(); ++i) d[i] = static_cast<std::uint16_t>(i * 2654435761u >> 16);
    ASSERT_TRUE(writePngGrey16(path("d.png").c_str(), ConstGrey16View::packed(d.data(), 64, 64)));
    auto r = tiny->readGrey16(path("d.png").c_str(), Grey16View::packed(d.data(), 64, 64));
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code(), ErrorCode::kCapacity);
}

}  // namespace
}  // namespace pickline
