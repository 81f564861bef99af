// Minimal NumPy .npy (format 1.0) writer and reader for the benchmark workloads: little-endian
// float32 / int32 / uint8 arrays, C order, so numpy.load and our own C++ peers read one file.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace pickline::bench {

// Writes `data` with `shape`; false (and errno) on an I/O error.
bool writeNpy(const std::string& path, const float* data, const std::vector<std::size_t>& shape);
bool writeNpy(const std::string& path, const std::int32_t* data, const std::vector<std::size_t>& shape);
bool writeNpy(const std::string& path, const std::uint8_t* data, const std::vector<std::size_t>& shape);

// Reads a float32 array written by writeNpy; empty on any mismatch, with the reason in `error`.
std::vector<float> readNpyFloat32(const std::string& path, std::vector<std::size_t>& shape, std::string& error);

}  // namespace pickline::bench
