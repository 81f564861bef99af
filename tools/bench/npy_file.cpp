#include "tools/bench/npy_file.hpp"

#include <cstdio>
#include <cstring>
#include <fstream>

namespace pickline::bench {

namespace {

bool write(const std::string& path, const char* descr, const void* data, std::size_t bytesPerItem,
           const std::vector<std::size_t>& shape) {
    std::string dims;
    std::size_t count = 1;
    for (std::size_t d : shape) {
        dims += std::to_string(d) + ",";
        count *= d;
    }
    if (shape.size() > 1) dims.pop_back();  // (n,) for one axis, (a,b) for more
    std::string header = "{'descr': '" + std::string(descr) + "', 'fortran_order': False, 'shape': (" + dims + "), }";
    // Magic (6) + version (2) + length (2) + header + '\n', padded to a multiple of 64.
    const std::size_t unpadded = 10 + header.size() + 1;
    header.append((64 - unpadded % 64) % 64, ' ');
    header += '\n';
    std::ofstream out(path, std::ios::binary);
    if (!out) return false;
    const unsigned char magic[8] = {0x93, 'N', 'U', 'M', 'P', 'Y', 1, 0};
    out.write(reinterpret_cast<const char*>(magic), 8);
    const auto len = static_cast<std::uint16_t>(header.size());
    const unsigned char lenBytes[2] = {static_cast<unsigned char>(len & 0xFF), static_cast<unsigned char>(len >> 8)};
    out.write(reinterpret_cast<const char*>(lenBytes), 2);
    out.write(header.data(), static_cast<std::streamsize>(header.size()));
    out.write(static_cast<const char*>(data), static_cast<std::streamsize>(count * bytesPerItem));
    return static_cast<bool>(out);
}

}  // namespace

bool writeNpy(const std::string& path, const float* data, const std::vector<std::size_t>& shape) {
    return write(path, "<f4", data, 4, shape);
}
bool writeNpy(const std::string& path, const std::int32_t* data, const std::vector<std::size_t>& shape) {
    return write(path, "<i4", data, 4, shape);
}
bool writeNpy(const std::string& path, const std::uint8_t* data, const std::vector<std::size_t>& shape) {
    return write(path, "|u1", data, 1, shape);
}

std::vector<float> readNpyFloat32(const std::string& path, std::vector<std::size_t>& shape, std::string& error) {
    shape.clear();
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        error = path + ": cannot open";
        return {};
    }
    char magic[10] = {};
    in.read(magic, 10);
    if (!in || std::memcmp(magic, "\x93NUMPY\x01\x00", 8) != 0) {
        error = path + ": not a version 1.0 .npy file";
        return {};
    }
    const std::size_t len = static_cast<unsigned char>(magic[8]) | (static_cast<std::size_t>(static_cast<unsigned char>(magic[9])) << 8);
    std::string header(len, '\0');
    in.read(header.data(), static_cast<std::streamsize>(len));
    if (!in || header.find("'<f4'") == std::string::npos || header.find("'fortran_order': False") == std::string::npos) {
        error = path + ": not a C-order float32 array";
        return {};
    }
    const std::size_t open = header.find('(');
    const std::size_t close = header.find(')', open);
    if (open == std::string::npos || close == std::string::npos) {
        error = path + ": no shape";
        return {};
    }
    std::size_t count = 1;
    for (std::size_t i = open + 1; i < close;) {
        std::size_t used = 0;
        const std::string rest = header.substr(i, close - i);
        if (rest.find_first_of("0123456789") == std::string::npos) break;
        const unsigned long long d = std::stoull(rest, &used);
        shape.push_back(static_cast<std::size_t>(d));
        count *= static_cast<std::size_t>(d);
        i += used;
        while (i < close && (header[i] == ',' || header[i] == ' ')) ++i;
    }
    std::vector<float> data(count);
    in.read(reinterpret_cast<char*>(data.data()), static_cast<std::streamsize>(count * sizeof(float)));
    if (!in) {
        error = path + ": truncated data";
        return {};
    }
    return data;
}

}  // namespace pickline::bench
