// One line of text per wire message, for people: the protocol monitor prints these.
#pragma once

#include <cstddef>
#include <cstdint>

#include "firmware/protocol/pickline_protocol.h"

namespace pickline {

// Writes e.g. "LINE frame=77 #5 camera p0=(-3276.8,0.0,3276.7)mm ... conf=0.79 support=812"
// into out (always terminated, truncated if small); returns the length written.
std::size_t describeMessage(const pl_message& message, char* out, std::size_t capacity) noexcept;

const char* messageTypeName(std::uint8_t type) noexcept;
const char* faultCodeName(std::uint16_t code) noexcept;
const char* commandName(std::uint8_t command) noexcept;
const char* profileName(std::uint8_t profile) noexcept;
// The pl_profile number of a profile name; PL_PROFILE_NONE for a name the protocol does not know.
std::uint8_t profileIdOf(const char* name) noexcept;

}  // namespace pickline
