#include "drivers/camera/camera_source.hpp"

namespace pickline {

const char* grabOutcomeName(GrabOutcome outcome) noexcept {
    switch (outcome) {
        case GrabOutcome::kFrame: return "frame";
        case GrabOutcome::kTimeout: return "timeout";
        case GrabOutcome::kError: return "error";
        case GrabOutcome::kEndOfStream: return "end of stream";
    }
    return "unknown";
}

}  // namespace pickline
