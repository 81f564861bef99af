// One targets line per frame (REPLAY-FORMAT.md "Targets"), formatted into a fixed buffer:
// {"frame": 0, "t_us": 0, "profile": "inspect", "status": "ok", ..., "stage_us": {...}}\n
// Millimetres with 3 decimals, unit vectors with 6, confidences with 4 (printf rounding, the
// same on every machine). Only the lists a profile fills (its TargetKind bits) appear.
#pragma once

#include <cstdint>

#include "firmware/app/frame_targets.hpp"
#include "firmware/app/stage_timer.hpp"
#include "firmware/app/text_buffer.hpp"

namespace pickline {

struct TargetsLine {
    std::int64_t frameId = 0;
    std::int64_t t_us = 0;
    const char* profile = "";
    const char* error = nullptr;            // null: status "ok"; else status "error" and this message
    const FrameTargets* targets = nullptr;  // null: no lists at all
    unsigned outputs = 0;                   // TargetKind bits
    const StageTimer* stages = nullptr;
};

// Appends the line and its newline; false when `out` ran out of room.
bool formatTargetsLine(TextBuffer& out, const TargetsLine& line) noexcept;

}  // namespace pickline
