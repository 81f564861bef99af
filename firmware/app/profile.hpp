// A profile is what the pipeline thread runs on every frame: a crop pipeline (litchi_branch,
// guava_pose, ...) or the built-in `inspect`. The frame loop owns the frame, the label map and
// the targets; the profile owns its buffers, all carved from the arena in configure().
//
// Adding a profile: one file in firmware/app/profiles/ defining its class and its
// make<Name>Profile() factory, and one PICKLINE_PROFILE line in profile_list.inc.
#pragma once

#include <string>

#include "algorithms/core/arena.hpp"
#include "algorithms/core/error.hpp"
#include "algorithms/core/image_view.hpp"
#include "drivers/camera/calibration.hpp"
#include "drivers/camera/rgbd_frame.hpp"
#include "firmware/app/frame_targets.hpp"
#include "firmware/app/stage_timer.hpp"
#include "firmware/config/config.hpp"

namespace pickline {

class Profile {
public:
    virtual ~Profile() = default;

    // The registry name ("inspect"), written into every targets line.
    virtual const char* name() const noexcept = 0;
    // TargetKind bits of the lists process() fills.
    virtual unsigned outputs() const noexcept = 0;
    // True when process() cannot work without a label map (the loop then refuses to start
    // without a segmenter that gives one); false when labels are optional extra input.
    virtual bool needsLabels() const noexcept = 0;
    // Lines for the start-up summary after configure() (a model the profile loaded, its card);
    // empty when there is nothing beyond the name. Start-up only: it may allocate.
    virtual std::string details() const { return {}; }

    // Checks the parameters and carves every buffer from `arena`. Called twice: on a sizing
    // arena (spans without memory: never write through them), then on the real arena.
    virtual Status configure(const Config& config, const Calibration& calibration, Arena& arena) = 0;

    // One frame (status kOk). `labels`: class per colour pixel, empty when no segmenter ran.
    // Fills `targets` (cleared by the caller) and times its stages on `timer`. Never allocates,
    // throws, blocks or logs; a frame it cannot handle is an error value, the next frame comes.
    virtual Status process(const RgbdFrame& frame, ConstLabelView labels, FrameTargets& targets,
                           StageTimer& timer) noexcept = 0;
};

}  // namespace pickline
