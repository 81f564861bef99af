// Registration in the other direction: depth samples into the colour image, so that image stages
// can run where thin objects are whole (the colour camera) and still get 3D points.
//
// Why: a Kinect V2 colour pixel is about a third of a depth pixel across (fx 1060 vs 365). A 2-6 mm
// fruit-bearing twig is 2-6 colour pixels wide but 0.7-2 depth pixels, and ToF depth drops out on
// such thin objects, so the depth-resolution label map of DepthRegistration (one colour label
// gathered per depth pixel, litchi paper eq. 1) breaks the twig into fragments or loses it. Here the
// label map stays at colour geometry and depth comes to it:
//
//  1. grid labels: the colour label map reduced by an integer `scale` (1 = colour resolution); a
//     cell is `priorityLabel` (twig) when any of its scale x scale colour pixels is, else fruit when
//     any is, else background. Thin twigs stay connected at any scale. Scale 2 has a branch-free
//     kernel (fastReduction) beside the plain loop.
//  2. splat: every depth pixel with a valid point (DepthRegistration's XYZ planes, working range
//     applied there) is moved into the colour frame, projected with the colour camera (its
//     distortion included) and lands in one grid cell; a z-buffer keeps, per cell, the sample with
//     the smallest colour-frame z (the surface the colour camera sees; ties: the lower depth-pixel
//     index, which is the first in scan order).
//  3. lookup(x, y): the nearest cell within `radius` (Euclidean, ties by row then column offset)
//     that holds a sample, optionally only a sample that landed on a cell of a given label (a twig
//     pixel takes its depth from samples that hit twig, not from the leaf behind it). Returns the
//     depth pixel index, whose XYZ is in the planes.
//
// Arithmetic is float32 in a fixed order, no libm beyond floor: bit-identical on x86_64 and aarch64.
// configure() carves everything; process() and lookup() never allocate.
#pragma once

#include <cstdint>
#include <span>

#include "algorithms/core/arena.hpp"
#include "algorithms/core/camera_model.hpp"
#include "algorithms/core/error.hpp"
#include "algorithms/core/image_view.hpp"
#include "algorithms/core/labels.hpp"
#include "algorithms/core/rigid_transform.hpp"
#include "algorithms/registration/colour_projection.hpp"
#include "algorithms/registration/xyz_planes.hpp"

namespace pickline::registration {

struct ColourGridParams {
    // Colour pixels per grid cell along each axis. 2 on a 1920x1080 Kinect V2 colour image gives
    // 960x540: twigs 1-3 cells wide, 2.4x the depth image's pixel count. Pipeline choice.
    int scale = 2;
    std::uint8_t priorityLabel = kLabelTwig;   // wins a cell when any of its pixels has it
    std::uint8_t secondLabel = kLabelFruit;    // next; every other class becomes background
    int maxLookupRadius = 6;                    // largest radius lookup() accepts, cells
    // Scale 2 label reduction by a branch-free kernel over pairs of rows (vectorised). false: the
    // plain loop over each cell's pixels, which tests hold it to. Same output either way.
    bool fastReduction = true;
};

struct ColourGridStats {
    std::uint32_t samples = 0;        // valid depth points that landed in the grid
    std::uint32_t outside = 0;        // valid depth points outside the colour image
    std::uint32_t occupiedCells = 0;  // cells holding a sample
};

class ColourGridRegistration {
public:
    static constexpr std::uint32_t kNoSample = 0xFFFFFFFFu;

    Status configure(const ColourGridParams& params, const CameraModel& depth,
                     const CameraModel& colour, const RigidTransform& colourFromDepth,
                     Arena& arena) noexcept;

    // colourLabels: the colour camera's size; xyz: depth camera's size (valid where z > 0).
    Expected<ColourGridStats> process(ConstLabelView colourLabels, const XyzPlanes& xyz) noexcept;
    // The same from the projections DepthRegistration already made (colourPixels(), colourZ():
    // per depth pixel the colour pixel index or kNoColourPixel, and the colour-frame z), so each
    // depth pixel is projected once per frame. The splat keeps the same z-buffer rule.
    Expected<ColourGridStats> process(ConstLabelView colourLabels, const XyzPlanes& xyz,
                                      std::span<const std::uint32_t> colourPixels,
                                      std::span<const float> colourZ) noexcept;

    // Only the splat, for a caller without a label map (the far survey reads depth at detector
    // boxes): labels() is all background, the cells and lookups as after process().
    Expected<ColourGridStats> processDepth(const XyzPlanes& xyz, std::span<const std::uint32_t> colourPixels,
                                           std::span<const float> colourZ) noexcept;

    // Depth pixel index (row-major in the depth image) of the nearest sample within `radius` cells
    // of grid cell (x, y), or kNoSample. requireLabel < 0: any sample; else only samples whose cell
    // has that grid label. radius is clamped to maxLookupRadius.
    std::uint32_t lookup(int x, int y, int radius, int requireLabel) const noexcept;
    // The same search, returning the grid cell (row-major) that holds the sample, or kNoSample.
    std::uint32_t lookupCell(int x, int y, int radius, int requireLabel) const noexcept;
    // Depth pixel index of the sample in a cell (kNoSample when empty).
    std::uint32_t sampleInCell(std::uint32_t cell) const noexcept { return cellSample_[cell]; }
    // Colour-frame z (mm) of that sample; meaningful only where sampleInCell(cell) != kNoSample.
    float sampleZInCell(std::uint32_t cell) const noexcept { return cellZ_[cell]; }

    // Grid labels of the last process() (this object's memory), width() x height().
    ConstLabelView labels() const noexcept { return labels_; }
    LabelView mutableLabels() const noexcept { return labels_; }
    int width() const noexcept { return gridWidth_; }
    int height() const noexcept { return gridHeight_; }
    int scale() const noexcept { return params_.scale; }
    // Focal lengths of the grid (colour focal / scale), pixels: mm per cell = z / focal.
    float focalX() const noexcept { return gridFx_; }

private:
    struct Offset {
        std::int16_t dx;
        std::int16_t dy;
        std::int32_t r2;
    };
    void reduceLabels(ConstLabelView colourLabels) noexcept;
    void reduceLabelsBy2(ConstLabelView colourLabels) noexcept;
    void splat(const XyzPlanes& xyz, ColourGridStats& stats) noexcept;
    void splatProjected(const XyzPlanes& xyz, std::span<const std::uint32_t> colourPixels,
                        std::span<const float> colourZ, ColourGridStats& stats) noexcept;
    void reduce(ConstLabelView colourLabels) noexcept;
    Status checkProjected(const XyzPlanes& xyz, std::span<const std::uint32_t> colourPixels,
                          std::span<const float> colourZ) const noexcept;

    ColourGridParams params_{};
    int colourWidth_ = 0, colourHeight_ = 0;
    int depthWidth_ = 0, depthHeight_ = 0;
    int gridWidth_ = 0, gridHeight_ = 0;
    ColourProjection projection_;
    float r_[9] = {};
    float t_[3] = {};
    float gridFx_ = 0.0f;
    LabelView labels_;
    std::span<std::uint32_t> cellSample_;  // depth pixel index per cell, kNoSample when empty
    std::span<float> cellZ_;               // colour-frame z of that sample
    std::span<Offset> offsets_;            // window offsets by increasing distance
    std::span<std::uint32_t> offsetsWithin_;  // offsets_ entries with r2 <= radius^2, per radius
    std::span<std::int32_t> offsetCells_;     // offsets_ as cell index steps (dy * width + dx)
    static constexpr unsigned kDivisorShift = 40;
    std::uint64_t rowDivisor_ = 1;          // colour index -> row by multiply and shift
    std::span<std::uint32_t> rowCell_;      // per colour row: first cell of its grid row
    std::span<std::uint32_t> columnCell_;   // per colour column: its grid column
};

}  // namespace pickline::registration
