// Writes small replay folders for tests (replay source, frame loop, end-to-end runs): tiny PNGs
// with known pixels, and manifest / calibration through the real writers.
#pragma once

#include <cstdint>
#include <string>

#include "drivers/replay/replay_format.hpp"
#include "tests/support/files.hpp"  // readFile

namespace pickline::test {

struct ReplayFixtureSpec {
    int colourWidth = 32;
    int colourHeight = 24;
    int depthWidth = 16;
    int depthHeight = 12;
    int frames = 5;
    std::int64_t period_us = 33333;
    bool truth = true;  // write labels.png and instances.png
};

// Depth of pixel (x, y) of frame f in millimetres: zeros, out-of-range and in-range values.
std::uint16_t fixtureDepth_mm(int f, int x, int y) noexcept;
// Label of colour pixel (x, y) of frame f.
std::uint8_t fixtureLabel(int f, int x, int y) noexcept;

// A fresh directory under /tmp, removed by the destructor.
class TempDir {
public:
    TempDir();
    ~TempDir();
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
    const std::string& path() const noexcept { return path_; }
    std::string file(const std::string& name) const { return path_ + "/" + name; }

private:
    std::string path_;
};

// Writes the folder; returns the manifest it wrote. Fails the calling test on error.
ReplayManifest writeReplayFixture(const std::string& dir, const ReplayFixtureSpec& spec);
Calibration fixtureCalibration(const ReplayFixtureSpec& spec);

void writeTextFile(const std::string& path, const std::string& text);

}  // namespace pickline::test
