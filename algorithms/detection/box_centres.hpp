// The 3D centre of each detection (litchi long/close paper Sec. 2.4: "the depth information of
// the center of bounding box", then the camera's calibration to camera coordinates), made robust:
// the median of the valid depths in a window around the box centre instead of one pixel.
//
// Depth comes registered to the colour image (registration/colour_grid_registration.hpp, the
// litchi pipeline's registration: every valid depth pixel projected into the colour camera, a
// z-buffer per grid cell keeping the nearest surface). The window is windowFraction of the box's
// width and height (at least one cell), centred on the box centre; the median is taken over the
// colour-frame z of the occupied cells in it (the mean of the two middle values for an even count).
// With fewer than minSamples valid cells the detection has no centre (counted). The point is the
// box centre back-projected at that depth through the colour camera model (its distortion
// included); pixel-centre coordinates are the box's edge coordinates minus 0.5 (detection.hpp).
//
// kSurface (the paper) keeps the point on the fruit's visible surface; kSphereCentre moves it
// along the viewing ray by the fruit radius estimated from the box size at that depth.
//
// Output: one point per located detection into a PointCloud (mm, colour camera frame; pixel =
// the detection's index), with its radius estimate. configure() carves the window scratch;
// process() never allocates.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "algorithms/core/arena.hpp"
#include "algorithms/core/camera_model.hpp"
#include "algorithms/core/error.hpp"
#include "algorithms/core/point_cloud.hpp"
#include "algorithms/detection/detection.hpp"
#include "algorithms/registration/colour_grid_registration.hpp"

namespace pickline::detection {

enum class CentreDepth : std::uint8_t {
    kSurface,       // the depth read at the box centre (the paper)
    kSphereCentre,  // pushed back by the radius estimated from the box
};

struct BoxCentreParams {
    // Window side as a fraction of the box's; pipeline choice (the paper reads the centre pixel):
    // a fifth of a fruit's box stays on the fruit and holds tens of depth samples at 1 m.
    float windowFraction = 0.2f;
    std::uint32_t minSamples = 3;          // fewer valid cells: no centre. Pipeline choice
    std::uint32_t maxWindowCells = 4096;   // scratch; larger windows are read with a stride
    CentreDepth centre = CentreDepth::kSurface;
};

struct BoxCentreStats {
    std::uint32_t located = 0;   // detections given a 3D point
    std::uint32_t noDepth = 0;   // too few valid depths in the window
    std::uint32_t overflow = 0;  // located, but the point cloud was full
};

class BoxCentres {
public:
    Status configure(const BoxCentreParams& params, const CameraModel& colourCamera, Arena& arena) noexcept;

    // `grid`: processed for this frame. Clears `centres` and fills it (pixel = detection index) and
    // radius_mm[k] for the k-th point (radius_mm.size() >= centres.capacity()).
    Expected<BoxCentreStats> process(std::span<const Detection> detections,
                                     const registration::ColourGridRegistration& grid, PointCloud& centres,
                                     std::span<float> radius_mm) noexcept;

    // The median depth (mm) of the window around one box, 0 when it has fewer than minSamples.
    float windowDepth(const Detection& d, const registration::ColourGridRegistration& grid) noexcept;

private:
    BoxCentreParams params_{};
    CameraModel colour_;
    std::span<float> window_;
};

// Median of values[0..n) (reorders them); n > 0.
float medianOf(float* values, std::size_t n) noexcept;

}  // namespace pickline::detection
