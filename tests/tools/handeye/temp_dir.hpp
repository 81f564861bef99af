// A fresh temporary folder for one test, removed with everything in it afterwards.
#pragma once

#include <filesystem>
#include <string>

#include <unistd.h>

namespace pickline::test {

class TempDir {
public:
    TempDir() {
        static int counter = 0;
        path_ =
            (std::filesystem::temp_directory_path() /
             ("pickline-handeye-" + std::to_string(::getpid()) + "-" + std::to_string(++counter)))
                .string();
        std::filesystem::remove_all(path_);
        std::filesystem::create_directories(path_);
    }
    ~TempDir() {
        std::error_code ec;
        std::filesystem::remove_all(path_, ec);
    }
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;

    const std::string& dir() const { return path_; }
    std::string path(const std::string& relative) const { return path_ + "/" + relative; }

private:
    std::string path_;
};

}  // namespace pickline::test
