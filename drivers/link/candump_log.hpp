// CAN traffic as candump log lines — "(1700000000.123456) can0 305#0102030405060708" for classic
// frames, "(…) can0 325##1<data>" for CAN FD (flags nibble after ##) — the format can-utils'
// candump -l writes and canplayer, python-can and most CAN tools read. The firmware's `log` CAN
// backend writes it where there is no bus; the protocol monitor reads it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "algorithms/core/error.hpp"
#include "drivers/link/can_frame.hpp"

namespace pickline {

// Formats one line (with '\n') into out; returns its length, or 0 when out is too small
// (a CAN FD frame needs at most 180 bytes).
std::size_t formatCandumpLine(const CanFrame& frame, std::int64_t t_us, const char* interface,
                              char* out, std::size_t capacity) noexcept;

struct CandumpRecord {
    std::int64_t t_us = 0;
    char interface[16] = {};
    CanFrame frame;
};

// Parses one line (without or with the trailing newline). Malformed lines are errors that say
// what is wrong; remote-request frames ("R") are reported as kFormat.
Expected<CandumpRecord> parseCandumpLine(std::string_view line) noexcept;

class CandumpWriter {
public:
    CandumpWriter() noexcept = default;
    ~CandumpWriter();
    CandumpWriter(CandumpWriter&& other) noexcept;
    CandumpWriter& operator=(CandumpWriter&& other) noexcept;
    CandumpWriter(const CandumpWriter&) = delete;
    CandumpWriter& operator=(const CandumpWriter&) = delete;

    // Creates or truncates `path`; "-" writes to standard output.
    static Expected<CandumpWriter> open(const char* path, const char* interface) noexcept;
    // One write(2) per frame, no heap.
    Status write(const CanFrame& frame, std::int64_t t_us) noexcept;

private:
    int fd_ = -1;
    bool ownsFd_ = false;
    char interface_[16] = {};
};

}  // namespace pickline
