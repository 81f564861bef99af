// The interface every segmenter implements: colour frame in, label map out (labels.hpp classes:
// background / fruit / twig, and the close-view classes where a model has them). The frame loop
// runs it in front of the crop profiles when the configuration says `segmenter = "dnn"|"gmm"`.
//
// Like the other stages: whatever can fail slowly (reading a model, checking its card) happens
// when the segmenter is made, at start-up; configure() carves the per-frame buffers from the
// arena and runs twice (on a sizing arena, then on the real one: never write through spans of a
// sizing arena); segment() is the per-frame call and never throws or allocates — except inside a
// third-party forward pass, which the implementation must name and measure (DESIGN.md rule 1).
#pragma once

#include <string>

#include "algorithms/core/arena.hpp"
#include "algorithms/core/error.hpp"
#include "algorithms/core/image_view.hpp"

namespace pickline {

class Segmenter {
public:
    virtual ~Segmenter() = default;

    // "dnn models/demo-seg.onnx", "gmm citrus"; for start-up lines and targets files.
    virtual const char* description() const noexcept = 0;
    // Further lines for start-up output (pickline --check), such as a model card's summary;
    // none by default.
    virtual std::string details() const { return {}; }

    // Frames will be colourWidth x colourHeight RGB8 (the camera's negotiated colour size).
    virtual Status configure(int colourWidth, int colourHeight, Arena& arena) = 0;

    // Writes one class per colour pixel into `labels` (same size as `colour`). An error leaves
    // `labels` unspecified; the loop reports the frame as failed and goes on.
    virtual Status segment(ConstColourView colour, LabelView labels) noexcept = 0;
};

}  // namespace pickline
