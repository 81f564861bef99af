#include "tests/drivers/replay/replay_fixture.hpp"

#include <stdlib.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include <gtest/gtest.h>

#include "drivers/image_io/png.hpp"

namespace pickline::test {

std::uint16_t fixtureDepth_mm(int f, int x, int y) noexcept {
    const int v = (x * 7 + y * 13 + f * 5) % 40;
    if (v < 4) return 0;                                        // holes
    if (v < 8) return static_cast<std::uint16_t>(300 + v);       // too near
    if (v > 36) return static_cast<std::uint16_t>(1500 + v);     // too far
    return static_cast<std::uint16_t>(550 + (v - 8) * 20 + f);   // inside 550-1200
}

std::uint8_t fixtureLabel(int f, int x, int y) noexcept {
    return static_cast<std::uint8_t>((x / 4 + y / 3 + f) % 4);
}

TempDir::TempDir() {
    char tmpl[] = "/tmp/pickline-test-XXXXXX";
    if (::mkdtemp(tmpl) == nullptr) {
        ADD_FAILURE() << "mkdtemp failed";
        return;
    }
    path_ = tmpl;
}

TempDir::~TempDir() {
    std::error_code ec;
    if (!path_.empty()) std::filesystem::remove_all(path_, ec);
}

Calibration fixtureCalibration(const ReplayFixtureSpec& spec) {
    Calibration c;
    c.colour.intrinsics = {spec.colourWidth, spec.colourHeight, 30.0, 30.0,
                           (spec.colourWidth - 1) / 2.0, (spec.colourHeight - 1) / 2.0, {}};
    c.depth.intrinsics = {spec.depthWidth, spec.depthHeight, 15.0, 15.0,
                          (spec.depthWidth - 1) / 2.0, (spec.depthHeight - 1) / 2.0, {}};
    c.depth.depthUnit_mm = 1.0;
    c.colourFromDepth.translation_mm = {52.0, 0.0, 0.0};
    return c;
}

namespace {

void writeFrame(const std::string& dir, const ReplayFixtureSpec& spec, int f) {
    char name[64];
    std::vector<Rgb8> rgb(static_cast<std::size_t>(spec.colourWidth * spec.colourHeight));
    std::vector<std::uint8_t> labels(rgb.size());
    std::vector<std::uint16_t> instances(rgb.size());
    for (int y = 0; y < spec.colourHeight; ++y) {
        for (int x = 0; x < spec.colourWidth; ++x) {
            const auto i = static_cast<std::size_t>(y * spec.colourWidth + x);
            rgb[i] = {static_cast<std::uint8_t>(x * 8), static_cast<std::uint8_t>(y * 8),
                      static_cast<std::uint8_t>(f)};
            labels[i] = fixtureLabel(f, x, y);
            instances[i] = static_cast<std::uint16_t>(labels[i] == 0 ? 0 : 1 + x / 8);
        }
    }
    std::vector<std::uint16_t> depth(static_cast<std::size_t>(spec.depthWidth * spec.depthHeight));
    for (int y = 0; y < spec.depthHeight; ++y) {
        for (int x = 0; x < spec.depthWidth; ++x) {
            depth[static_cast<std::size_t>(y * spec.depthWidth + x)] = fixtureDepth_mm(f, x, y);
        }
    }
    std::snprintf(name, sizeof name, "/frames/%06d.colour.png", f);
    ASSERT_TRUE(writePngRgb8((dir + name).c_str(),
                             ConstColourView::packed(rgb.data(), spec.colourWidth, spec.colourHeight)));
    std::snprintf(name, sizeof name, "/frames/%06d.depth.png", f);
    ASSERT_TRUE(writePngGrey16((dir + name).c_str(),
                               ConstGrey16View::packed(depth.data(), spec.depthWidth, spec.depthHeight)));
    if (!spec.truth) return;
    std::snprintf(name, sizeof name, "/frames/%06d.labels.png", f);
    ASSERT_TRUE(writePngGrey8((dir + name).c_str(),
                              ConstLabelView::packed(labels.data(), spec.colourWidth, spec.colourHeight)));
    std::snprintf(name, sizeof name, "/frames/%06d.instances.png", f);
    ASSERT_TRUE(writePngGrey16((dir + name).c_str(), ConstGrey16View::packed(
                                                         instances.data(), spec.colourWidth, spec.colourHeight)));
}

}  // namespace

ReplayManifest writeReplayFixture(const std::string& dir, const ReplayFixtureSpec& spec) {
    std::filesystem::create_directories(dir + "/frames");
    ReplayManifest m;
    m.crop = "litchi";
    m.sensor = "test-sensor";
    m.view = "canopy";
    m.generator = "replay fixture";
    for (int f = 0; f < spec.frames; ++f) {
        writeFrame(dir, spec, f);
        char base[32];
        std::snprintf(base, sizeof base, "frames/%06d", f);
        ReplayFrameEntry e;
        e.index = f;
        e.t_us = f * spec.period_us;
        e.colour = std::string(base) + ".colour.png";
        e.depth = std::string(base) + ".depth.png";
        if (spec.truth) {
            e.labels = std::string(base) + ".labels.png";
            e.instances = std::string(base) + ".instances.png";
        }
        m.frames.push_back(e);
    }
    auto wm = writeManifest(dir, m);
    EXPECT_TRUE(wm) << wm.error().message();
    auto wc = writeCalibration(dir + "/calibration.json", fixtureCalibration(spec));
    EXPECT_TRUE(wc) << wc.error().message();
    return m;
}

void writeTextFile(const std::string& path, const std::string& text) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << text;
    ASSERT_TRUE(out.good()) << path;
}

}  // namespace pickline::test
