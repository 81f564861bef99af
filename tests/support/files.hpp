// Files in tests. The project's source root: ctest sets PICKLINE_SOURCE_DIR (tests/CMakeLists.txt)
// and runs every test from that folder, so "." is the fallback when a test binary is started by hand
// there.
#pragma once

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>

namespace pickline::test {

inline std::string sourceRoot() {
    const char* root = std::getenv("PICKLINE_SOURCE_DIR");
    return root != nullptr ? std::string(root) : std::string(".");
}

// A path under the source root, e.g. sourcePath("models/gmm/citrus.gmm").
inline std::string sourcePath(std::string_view relative) {
    return sourceRoot() + "/" + std::string(relative);
}

// A whole file's bytes ("" when it cannot be read).
inline std::string readFile(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

}  // namespace pickline::test
