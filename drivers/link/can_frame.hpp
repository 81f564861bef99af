// A CAN frame as pickline's drivers pass it around: classic (up to 8 bytes) or FD (up to 64).
#pragma once

#include <cstdint>

namespace pickline {

struct CanFrame {
    std::uint32_t id = 0;        // 11-bit standard identifier (29-bit with `extended`)
    bool extended = false;
    bool fd = false;
    std::uint8_t length = 0;     // data bytes
    std::uint8_t data[64] = {};
};

}  // namespace pickline
