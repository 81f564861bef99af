// Registration of the depth image to the colour label map through the calibrated camera pair
// (litchi paper Sec. II-B-1, eq. 1-2), with the paper's working range.
//
// For every depth pixel (u, v) with depth z = count * depthUnit_mm inside [minDepth_mm,
// maxDepth_mm]: the point p = z * ray(u, v) in the depth camera frame (ray = undistorted
// back-projection with unit z, precomputed at configure time), moved to the colour frame
// (colourFromDepth), projected with the colour camera's distortion and rounded to the nearest colour
// pixel, whose label it takes. The outputs are at depth resolution:
//   - labels: the aligned label map; background where there is no depth, the depth is out of range,
//     or the colour pixel falls outside the colour image (the point still has valid XYZ then);
//   - x/y/z planes in mm in the depth frame; no depth or out of range -> z = kNoDepth_mm, x = y = 0.
//
// The mapping is a gather: each depth pixel reads one colour pixel, so several depth pixels may read
// the same colour pixel (the colour image is finer, or surfaces at different depths line up along
// one colour ray) and all of them take its label. No z-buffer is kept: a depth pixel hidden from the
// colour camera by a nearer surface takes that surface's label, as eq. 1 does. The paper's W matrix
// drops the perspective division by the colour-frame depth and ignores distortion; this stage does
// the exact projection, which equals eq. 1 when the rotation is the identity and there is no
// distortion.
//
// Arithmetic is float32 with a fixed order (no libm beyond floor), so the output is bit-identical on
// x86_64 and aarch64.
#pragma once

#include <cstdint>
#include <span>

#include "algorithms/core/arena.hpp"
#include "algorithms/core/camera_model.hpp"
#include "algorithms/core/error.hpp"
#include "algorithms/core/image_view.hpp"
#include "algorithms/core/kernel.hpp"
#include "algorithms/core/rigid_transform.hpp"
#include "algorithms/registration/colour_projection.hpp"
#include "algorithms/registration/xyz_planes.hpp"

namespace pickline::registration {

struct RegistrationParams {
    double minDepth_mm = 550.0;   // litchi paper Sec. II-B-3: depth data between 550 mm and 1200 mm
    double maxDepth_mm = 1200.0;  // litchi paper Sec. II-B-1: "within 1200mm", beyond is background
    // Gather the colour label of every depth pixel into alignedLabels() (eq. 1). A caller that
    // needs only the XYZ planes and the projections (the colour grid) turns it off: the gather is
    // a random read of the colour label map per pixel. Off: alignedLabels() is all background.
    bool gatherLabels = true;
    // Kernel::kVector: four depth pixels a step in float32 lanes (GCC vector types: one Advanced
    // SIMD register on aarch64, SSE on x86_64), each lane the scalar expression in the same
    // order, so the outputs are bit-identical; Kernel::kScalar: the plain per-pixel loop, kept as
    // its reference (tests hold the two equal). Not in the paper.
    Kernel kernel = Kernel::kVector;
};

struct RegistrationStats {
    std::uint32_t valid = 0;          // depth pixels inside the working range
    std::uint32_t noDepth = 0;        // depth count 0
    std::uint32_t outOfRange = 0;     // depth outside [min, max]
    std::uint32_t outsideColour = 0;  // valid, but the colour pixel is outside the colour image
};

class DepthRegistration {
public:
    // Precomputes the rays and carves the output planes and label map (depth resolution) from the
    // arena. Fails on an invalid camera pair or range.
    Status configure(const RegistrationParams& params, const CameraModel& depth,
                     const CameraModel& colour, const RigidTransform& colourFromDepth,
                     Arena& arena) noexcept;

    // Registers one frame. `depth` must be the depth camera's size, `colourLabels` the colour
    // camera's (not read, and may be empty, with gatherLabels off). Writes the outputs below;
    // never allocates.
    Expected<RegistrationStats> process(ConstDepthView depth, ConstLabelView colourLabels) noexcept;

    // Outputs of the last process(); owned by this object (arena memory).
    ConstLabelView alignedLabels() const noexcept { return labels_; }
    XyzPlanes xyz() const noexcept { return {x_, y_, z_}; }
    // Per depth pixel (row-major): the colour pixel (row-major index) it projects to and its
    // colour-frame z, for the colour grid's splat; kNoColourPixel where there is no valid point or
    // it falls outside the colour image.
    static constexpr std::uint32_t kNoColourPixel = 0xFFFFFFFFu;
    std::span<const std::uint32_t> colourPixels() const noexcept { return colourPixel_; }
    std::span<const float> colourZ() const noexcept { return colourZ_; }
    int width() const noexcept { return width_; }
    int height() const noexcept { return height_; }

private:
    // Row v of every output plane: what both kernels write.
    struct RowOutputs {
        float* x;
        float* y;
        float* z;
        std::uint8_t* labels;
        std::uint32_t* colourPixel;
        float* colourZ;
    };
    RowOutputs rowOutputs(int v) noexcept {
        const std::size_t base = static_cast<std::size_t>(v) * static_cast<std::size_t>(width_);
        return {x_.row(v), y_.row(v), z_.row(v), labels_.row(v), colourPixel_.data() + base, colourZ_.data() + base};
    }
    void registerRow(const std::uint16_t* depthRow, int v, ConstLabelView colourLabels,
                     RegistrationStats& stats) noexcept {
        registerPixels(depthRow, v, 0, colourLabels, stats);
    }
    // Pixels u0 .. width - 1 of row v, one at a time (the scalar kernel, and the vector one's tail).
    void registerPixels(const std::uint16_t* depthRow, int v, int u0, ConstLabelView colourLabels,
                        RegistrationStats& stats) noexcept;
    void registerRowLanes(const std::uint16_t* depthRow, int v, ConstLabelView colourLabels,
                          RegistrationStats& stats) noexcept;

    RegistrationParams params_{};
    int width_ = 0;
    int height_ = 0;
    int colourWidth_ = 0;
    int colourHeight_ = 0;
    float depthUnit_mm_ = 1.0f;
    float minDepth_mm_ = 0.0f;
    float maxDepth_mm_ = 0.0f;
    bool gatherLabels_ = true;
    Kernel kernel_ = Kernel::kVector;
    // Colour camera (its float coefficients also feed the lanes).
    ColourProjection projection_;
    float tx_ = 0.0f, ty_ = 0.0f, tz_ = 0.0f;
    // Per depth pixel: the unit-z ray in the depth frame (x, y; z = 1) and the same ray rotated
    // into the colour frame (rx, ry, rz), so a frame costs multiplies and one projection per pixel.
    std::span<float> rayX_, rayY_;
    std::span<float> rotX_, rotY_, rotZ_;
    ImageView<float> x_, y_, z_;
    LabelView labels_;
    std::span<std::uint32_t> colourPixel_;
    std::span<float> colourZ_;
};

}  // namespace pickline::registration
