// 8-connected components of the pixels of a label map whose class is in a set, with the area,
// bounding box and centre of each: the instance split of the litchi long/close paper's close shot
// (a semantic map's bunch and bifurcate-stem classes into instances), and the pieces of a mask.
//
// A breadth-first flood from each unvisited member pixel in raster order, over an explicit queue
// of one frame's pixels (no recursion); components are numbered in the order their first pixel
// comes in raster order, so the numbering is deterministic. A component with fewer than minArea
// pixels, or one beyond maxComponents, is dropped: its pixels are marked kDropped in the label
// image and counted, never silently lost.
//
// configure() carves the label image, the queue and the component table; process() never
// allocates.
#pragma once

#include <array>
#include <cstdint>
#include <initializer_list>
#include <span>

#include "algorithms/core/arena.hpp"
#include "algorithms/core/error.hpp"
#include "algorithms/core/image_view.hpp"

namespace pickline::morphology {

// Which label values make a component: member[v] for the value v.
struct LabelSet {
    std::array<bool, 256> member{};

    static LabelSet of(std::initializer_list<std::uint8_t> values) noexcept {
        LabelSet s;
        for (std::uint8_t v : values) s.member[v] = true;
        return s;
    }
    // Every non-zero value (a 0/1 mask).
    static LabelSet nonZero() noexcept {
        LabelSet s;
        s.member.fill(true);
        s.member[0] = false;
        return s;
    }
};

struct Component {
    int x0 = 0, y0 = 0, x1 = -1, y1 = -1;  // bounding box, inclusive, in the processed view
    std::uint32_t area = 0;                // pixels
    double sumX = 0.0, sumY = 0.0;         // of the pixel coordinates, for the centre
    std::uint32_t firstPixel = 0;          // row-major index of the first pixel in raster order

    double centreX() const noexcept { return area > 0 ? sumX / area : 0.0; }
    double centreY() const noexcept { return area > 0 ? sumY / area : 0.0; }
};

struct ComponentParams {
    std::uint32_t maxComponents = 256;  // components kept; must be < kDropped
    std::uint32_t minArea = 1;          // smaller components are dropped
};

struct ComponentStats {
    std::uint32_t components = 0;       // kept
    std::uint32_t droppedSmall = 0;     // components below minArea
    std::uint32_t droppedOverflow = 0;  // components beyond maxComponents
    std::uint32_t memberPixels = 0;     // pixels in the set
};

class ConnectedComponents {
public:
    // Label value of a pixel in a dropped component; 0 is a pixel outside the set.
    static constexpr std::uint16_t kDropped = 0xFFFF;

    Status configure(const ComponentParams& params, int maxWidth, int maxHeight,
                     Arena& arena) noexcept;

    // Labels the 8-connected components of `image`'s pixels whose value is in `set`. labels():
    // same size as `image`, k + 1 for component k, 0 outside the set, kDropped in a dropped one.
    Expected<ComponentStats> process(ConstLabelView image, const LabelSet& set) noexcept;

    // Of the last process(); this object's memory.
    ImageView<const std::uint16_t> labels() const noexcept { return labels_; }
    std::span<const Component> components() const noexcept { return {components_.data(), count_}; }

private:
    void flood(ConstLabelView image, const LabelSet& set, int sx, int sy, std::uint16_t value,
               Component& c) noexcept;
    void mark(std::uint32_t pixels, std::uint16_t value) noexcept;

    ComponentParams params_{};
    int maxWidth_ = 0, maxHeight_ = 0;
    std::span<std::uint16_t> labelStorage_;
    ImageView<std::uint16_t> labels_;
    std::span<std::uint32_t> queue_;
    std::span<Component> components_;
    std::size_t count_ = 0;
};

}  // namespace pickline::morphology
