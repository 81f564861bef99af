// One captured colour + depth frame, as every camera source delivers it (PX4 habit: a plain
// struct that starts with its identity and timestamps). The views point into buffers the caller
// owns (a frame ring slot sized once from CameraFormat); a source only fills pixels and fields.
#pragma once

#include <cstdint>

#include "algorithms/core/image_view.hpp"

namespace pickline {

using InstanceView = ImageView<std::uint16_t>;  // object index + 1 per colour pixel, 0 = none
using ConstInstanceView = ImageView<const std::uint16_t>;

enum class FrameStatus : std::uint8_t {
    kEmpty,  // never filled
    kOk,     // every image decoded / captured
    kError,  // the grab failed; ids and timestamps are valid, pixels are not
};

struct RgbdFrame {
    std::int64_t frameId = -1;          // source's frame number (replay: the manifest index)
    std::uint64_t sequence = 0;         // grabs since start, counts loops and drops
    std::int64_t colourTimestamp_us = 0;  // capture time (replay: the manifest t_us)
    std::int64_t depthTimestamp_us = 0;
    FrameStatus status = FrameStatus::kEmpty;
    bool hasLabels = false;             // truth label map filled for this frame
    bool hasInstances = false;          // truth instance map filled for this frame

    ColourView colour;                  // RGB8, colour camera resolution
    DepthView depth;                    // depth counts (CameraFormat depth unit), 0 = none
    LabelView labels;                   // truth classes (labels.hpp); empty view if never available
    InstanceView instances;             // truth instances; empty view if never available
};

}  // namespace pickline
