// Helpers shared by the scene generator's tests: small scenes, scratch folders, file hashes.
#pragma once

#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "tools/scenegen/scene_params.hpp"

namespace pickline::scenegen::test {

// The crop's defaults at a small resolution with the sensors' aspect ratios, so a frame renders in
// milliseconds.
inline SceneParams smallParams(Crop crop, SensorKind sensor, View view = View::kCanopy) {
    SceneParams p = defaultSceneParams(crop, sensor, view);
    p.colourWidth = 192;
    p.colourHeight = 108;
    if (sensor == SensorKind::kKinectV2) {
        p.depthWidth = 128;
        p.depthHeight = 106;
    } else {
        p.depthWidth = 212;
        p.depthHeight = 120;
    }
    return p;
}

inline std::string sourceDir() {
    const char* dir = std::getenv("PICKLINE_SOURCE_DIR");
    return dir != nullptr ? dir : ".";
}

// A fresh folder under the system's temporary directory, removed when the object goes.
class ScratchDir {
public:
    explicit ScratchDir(const std::string& name)
        : path_(std::filesystem::temp_directory_path() /
                ("pickline-scenegen-" + name + "-" + std::to_string(::getpid()))) {
        std::filesystem::remove_all(path_);
        std::filesystem::create_directories(path_);
    }
    ~ScratchDir() {
        std::error_code ec;
        std::filesystem::remove_all(path_, ec);
    }
    ScratchDir(const ScratchDir&) = delete;
    ScratchDir& operator=(const ScratchDir&) = delete;
    std::string str() const { return path_.string(); }

private:
    std::filesystem::path path_;
};

inline std::vector<char> readBytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// 64-bit FNV-1a of a file's bytes.
inline std::uint64_t fileHash(const std::string& path) {
    std::uint64_t h = 0xcbf29ce484222325ULL;
    for (char c : readBytes(path)) {
        h ^= static_cast<std::uint8_t>(c);
        h *= 0x100000001b3ULL;
    }
    return h;
}

// Every regular file under `dir`, relative paths, sorted.
inline std::vector<std::string> filesUnder(const std::string& dir) {
    std::vector<std::string> files;
    for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) {
        if (e.is_regular_file()) files.push_back(std::filesystem::relative(e.path(), dir).string());
    }
    std::sort(files.begin(), files.end());
    return files;
}

}  // namespace pickline::scenegen::test
