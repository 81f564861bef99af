// The close shot of the litchi long/close paper (Sec. 2.5, Sec. 3.3.3, Fig. 9 "Point + Line"): from
// the instance masks of the bunches and bifurcate stems in the colour image (segmentation/
// instances.hpp) and the depth image to one positioning line of the fruit-bearing stem, its
// picking point and the depth reference point:
//
//   selection    the bunch nearest the image's centre line, the bifurcate stems whose centre lies
//                in it, the uppermost as the main fork (main_fork.hpp; steps 2-4)
//   stem_mask    the bunch mask above the main fork, binarised; its largest piece (stem_mask.hpp)
//   registration depth -> colour camera (registration/depth_registration.hpp, this profile's
//                working range), splatted into the colour grid (colour_grid_registration.hpp)
//   reference    the depth reference point: the median colour-frame z of the registered depth
//                samples that land on the main fork's mask within a window around its centre
//                (the window is referenceWindow of the fork's box; median: detection/
//                box_centres.hpp medianOf), and the fork centre back-projected at that depth
//   line         Zhang-Suen, burrs, pruning, the path lifted at the reference depth, PCA; the
//                picking point at the line's top end (stem_line.hpp; steps 5-6)
//
// Output, depth camera frame (REPLAY-FORMAT.md): the line (p0 = lower end, p1 = top = picking
// point, direction p0 -> p1, up) and the reference point, in a fixed result. What was not found is a
// flag of the result (no bunch, no fork inside it, empty stem mask, no depth at the fork, a stem
// larger than the configured box, no line from the skeleton), never an error: errors are kept for
// input of the wrong shape.
//
// configure() carves every buffer; process() never allocates.
#pragma once

#include <cstdint>
#include <span>

#include <Eigen/Core>

#include "algorithms/core/arena.hpp"
#include "algorithms/core/camera_model.hpp"
#include "algorithms/core/error.hpp"
#include "algorithms/core/image_view.hpp"
#include "algorithms/core/rigid_transform.hpp"
#include "algorithms/core/targets.hpp"
#include "algorithms/pipelines/stage_hooks.hpp"
#include "algorithms/pipelines/stem_close/main_fork.hpp"
#include "algorithms/pipelines/stem_close/stem_line.hpp"
#include "algorithms/pipelines/stem_close/stem_mask.hpp"
#include "algorithms/registration/colour_grid_registration.hpp"
#include "algorithms/registration/depth_registration.hpp"
#include "algorithms/segmentation/instances.hpp"

namespace pickline::pipelines {

struct StemCloseParams {
    // Working range of the close shot: the camera stands about 100 mm in front of the bunch's box
    // (Sec. 3.3.3), so the stem and forks are 100-300 mm away. Pipeline choice around the paper's
    // figure (the far survey's 550-1200 mm range would see nothing).
    registration::RegistrationParams registration{
        .minDepth_mm = 60.0, .maxDepth_mm = 600.0, .gatherLabels = false};
    // Colour pixels per cell of the registered depth; 2 keeps tens of cells on a fork at 100 mm.
    registration::ColourGridParams grid{.scale = 2};
    CentreRule centreRule = CentreRule::kCentreLine;
    StemMaskParams stemMask;
    StemLineParams line;
    // The largest box of the kept stem piece the line stages take, pixels (clamped to the colour
    // image); their buffers are sized by it, a larger stem gives the flag kStemCloseTooLarge.
    // Pipeline choice: a 30-80 mm stem at 100-150 mm is 180-730 px long at f = 910 px, leaning
    // less than 45 degrees from the vertical.
    int maxStemWidth_px = 640;
    int maxStemHeight_px = 720;
    // Side of the reference window as a fraction of the fork's box, centred on the fork's mask
    // centre; only samples on the fork's mask count. Pipeline choice: the paper takes "the center
    // point of the main bifurcate stem"; a median over its middle half is robust to holes and to
    // the background seen past its edges.
    float referenceWindow = 0.5f;
    // The reference depth is the median of the front surface among those samples: from the nearest
    // depth d at which at least max(minDepthSamples, referenceFrontShare of them) lie within
    // referenceBand_mm, the samples up to d + referenceBand_mm. The fork's mask covers the gaps
    // between its daughters too, so what shows through them (fruits, leaves, the wall behind) can
    // be most of its samples; nothing in front of the stem is labelled fork. Pipeline choice: a
    // stem 2.4-5 mm thick plus depth noise.
    float referenceBand_mm = 10.0f;
    float referenceFrontShare = 0.1f;
    std::uint32_t minDepthSamples = 3;     // fewer on the fork: no depth. Pipeline choice
    // The stem's lean towards or away from the camera, from the registered depth on the stem mask
    // itself: the median over its samples of (z - reference z) / (their height above the fork),
    // samples at least minTiltSpan_mm above or below the fork and leaning at most maxLean (dz per
    // unit of height); every path pixel is then lifted at the reference depth plus that lean times
    // its height, so the line passes through the reference point and tilts with the stem. Fewer
    // than minDepthSamples such samples, or stemTilt false: the paper's flat line at the
    // reference depth. Pipeline choice: the paper lifts the line at one depth (Sec. 2.5), which
    // puts the top of a stem leaning 0.3 over 60 mm 18 mm off it.
    bool stemTilt = true;
    float maxLean = 1.0f;
    float minTiltSpan_mm = 5.0f;
    std::uint32_t maxWindowCells = 16384;  // scratch; larger windows are read with a stride
};

enum StemCloseFlags : std::uint16_t {
    kStemCloseNoBunch = 1u << 0,    // no bunch instance
    kStemCloseNoFork = 1u << 1,     // no bifurcate stem with its centre inside the bunch
    kStemCloseEmptyStem = 1u << 2,  // nothing (or a sliver) of the bunch above the main fork
    kStemCloseNoDepth = 1u << 3,    // too few valid depths on the main fork
    kStemCloseNoLine = 1u << 4,     // the skeleton gave no line (too short, no spread)
    kStemCloseBroken = 1u << 5,     // note: the stem mask was in pieces; the largest was used
    kStemCloseDropped = 1u << 6,    // note: the instance source dropped instances
    kStemCloseTooLarge = 1u << 7,   // the stem's box exceeds maxStemWidth_px x maxStemHeight_px
};
// The flags that mean "no line".
inline constexpr std::uint16_t kStemCloseFailures = kStemCloseNoBunch | kStemCloseNoFork |
                                                    kStemCloseEmptyStem | kStemCloseNoDepth |
                                                    kStemCloseNoLine | kStemCloseTooLarge;

// The names of the failure flags set in `flags`, for messages: "no bunch", "no fork inside the
// bunch", ...; the first failure only ("" when none).
const char* stemCloseFailure(std::uint16_t flags) noexcept;

struct StemCloseResult {
    std::uint16_t flags = 0;
    bool found() const noexcept { return (flags & kStemCloseFailures) == 0; }

    std::uint32_t bunches = 0;  // instances given
    std::uint32_t forks = 0;
    int bunch = -1;                 // index of the chosen bunch among the instances, -1: none
    int fork = -1;                  // index of the main fork, -1: none
    std::uint32_t forksInside = 0;  // bifurcate stems inside the bunch

    // Depth reference point: the main fork's centre (pixels) at the median depth of its samples.
    Eigen::Vector2f reference_px = Eigen::Vector2f::Zero();
    float referenceZ_mm = 0.0f;  // colour-frame z; 0: none
    std::uint32_t depthSamples = 0;
    // The stem's lean (dz per unit of height above the fork, + away from the camera going up) and
    // the samples it came from; 0 and 0: the flat line.
    float lean = 0.0f;
    std::uint32_t leanSamples = 0;
    Eigen::Vector3f reference_mm = Eigen::Vector3f::Zero();  // depth camera frame

    StemMaskStats stemMask;
    StemLineStats lineStats;
    PickingLine line;  // depth camera frame; valid when found()
    StemLine2d image;  // the line's ends in the colour image, pixels

    registration::RegistrationStats registration;
};

class StemClosePipeline {
public:
    Status configure(const StemCloseParams& params, const CameraModel& depthCamera,
                     const CameraModel& colourCamera, const RigidTransform& colourFromDepth,
                     Arena& arena) noexcept;

    // depth: the depth camera's image; instances: masks in the colour image (colour camera size).
    Expected<StemCloseResult> process(ConstDepthView depth,
                                      const segmentation::Instances& instances,
                                      const StageHooks& hooks = {}) noexcept;

    // Of the last process() that reached these stages: the stem mask (its box at stemX0/Y0) and
    // the path the line was fitted to (same box).
    ConstLabelView stemMask() const noexcept { return stemMask_.mask(); }
    ConstLabelView stemPath() const noexcept { return line_.skeleton(); }
    int stemX0() const noexcept { return stemMask_.x0(); }
    int stemY0() const noexcept { return stemMask_.y0(); }

private:
    float referenceDepth(const segmentation::InstanceMask& fork, std::uint32_t& samples) noexcept;
    float stemLean(float forkRow, float z_mm, std::uint32_t& samples) noexcept;

    StemCloseParams params_{};
    CameraModel colour_;
    RigidTransform depthFromColour_;
    registration::DepthRegistration registration_;
    registration::ColourGridRegistration grid_;
    StemMask stemMask_;
    StemLine line_;
    std::span<float> window_;
};

}  // namespace pickline::pipelines
