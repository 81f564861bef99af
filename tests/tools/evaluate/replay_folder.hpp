// A small replay folder written by a test into a fresh temporary directory, removed afterwards.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "drivers/replay/replay_format.hpp"

namespace pickline::test {

class ReplayFolder {
public:
    ReplayFolder();
    ~ReplayFolder();
    ReplayFolder(const ReplayFolder&) = delete;
    ReplayFolder& operator=(const ReplayFolder&) = delete;

    const std::string& dir() const { return dir_; }
    std::string path(const std::string& relative) const { return dir_ + "/" + relative; }

    // Adds frame `index` to the manifest; with `truthJson` non-empty also writes its truth.json,
    // and with `labels` non-empty (width x height) its labels.png.
    void addFrame(int index, const std::string& truthJson,
                  const std::vector<std::uint8_t>& labels = {}, int width = 0, int height = 0);
    // Writes any text file under the folder (targets, profiles, broken truth).
    void writeText(const std::string& relative, const std::string& text) const;
    // Writes manifest.json and calibration.json (identity extrinsics, a 640x480 colour camera).
    void finish();

    ReplayManifest manifest;
    Calibration calibration;

private:
    std::string dir_;
};

// Runs a command-line entry point, capturing what it prints.
struct CliResult {
    int status = 0;
    std::string out;
    std::string err;
};
CliResult runCli(int (*entry)(int, const char* const*, std::FILE*, std::FILE*),
                 const std::vector<std::string>& args);

}  // namespace pickline::test
