// Instance masks for the close shot of the litchi long/close paper (Sec. 2.5): the fruit bunches
// and the bifurcate stems in the colour image, one mask each, as its Mask R-CNN gives them. Two
// sources give them through InstanceSource:
//  - LabelInstances (label_instances.hpp): a semantic label map's bunch and bifurcate-stem classes
//    split into 8-connected instances (the DNN segmenter's or a replay's truth labels);
//  - a user's instance-segmentation model: an adapter that fills InstanceMasks from the model's
//    per-object masks (none ships here; tests use a double that hands over prepared masks).
//
// A mask is a view of its bounding box in memory the source owns (arena): the pixel (x, y) of the
// colour image belongs to the instance when it lies in the box and mask.at(x - x0, y - y0) equals
// `value`. So instances may overlap (a bifurcate stem lies inside its bunch) and many instances
// may share one label image (value = the instance's number there). Valid until the source's next
// process().
#pragma once

#include <cstdint>
#include <span>

#include "algorithms/core/arena.hpp"
#include "algorithms/core/error.hpp"
#include "algorithms/core/image_view.hpp"

namespace pickline::segmentation {

struct InstanceMask {
    int x0 = 0, y0 = 0;                   // colour pixel of mask's (0, 0): the box's top left
    ImageView<const std::uint16_t> mask;  // the box, width() x height()
    std::uint16_t value = 1;              // mask value of this instance's pixels
    std::uint32_t area = 0;               // pixels
    float centreX_px = 0.0f;              // mask centre: the mean of its pixel coordinates
    float centreY_px = 0.0f;
    float score = 1.0f;  // the model's confidence; 1 for a label map

    bool contains(int x, int y) const noexcept {
        const int mx = x - x0;
        const int my = y - y0;
        return mask.contains(mx, my) && mask.at(mx, my) == value;
    }
    int x1() const noexcept { return x0 + mask.width() - 1; }  // inclusive
    int y1() const noexcept { return y0 + mask.height() - 1; }
};

// One frame's instances; spans into the source's memory.
struct Instances {
    std::span<const InstanceMask> bunches;
    std::span<const InstanceMask> forks;  // bifurcate stems
    std::uint32_t dropped = 0;            // instances the source had no room for or found too small
};

class InstanceSource {
public:
    virtual ~InstanceSource() = default;

    // "labels 4+5 / 5", "maskrcnn models/x.onnx"; for start-up lines.
    virtual const char* description() const noexcept = 0;
    // Frames will be colourWidth x colourHeight. Runs twice (a sizing arena, then the real one).
    virtual Status configure(int colourWidth, int colourHeight, Arena& arena) noexcept = 0;
    // One frame: the colour image and, where a segmenter ran, its label map (empty otherwise).
    // Never allocates or throws (a model's forward pass excepted, named and measured by it).
    virtual Expected<Instances> process(ConstColourView colour, ConstLabelView labels) noexcept = 0;
};

}  // namespace pickline::segmentation
