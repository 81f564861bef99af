// The far survey of the litchi long/close paper (Sec. 2.4, 3.2), from the depth image and the
// detections of individual fruits in the colour image to a bunch list:
//
//   registration   depth -> colour camera (registration/depth_registration.hpp, working range),
//                  splatted into the colour grid without labels (colour_grid_registration.hpp)
//   centres        3D point per detection: valid-depth median around the box centre
//                  (detection/box_centres.hpp)
//   bunches        DBSCAN over the centres, axis-aligned and PCA boxes, picking order
//                  (bunch_boxes.hpp)
//   viewpoints     close-range camera position per bunch, camera and robot frames
//                  (close_viewpoint.hpp)
//
// The detector runs in front of it (detection/dnn_detector.hpp in the firmware's bunch_survey
// profile); tests give detections directly. Fruit centres and boxes are in the colour camera frame.
//
// configure() carves every buffer; process() never allocates.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "algorithms/core/arena.hpp"
#include "algorithms/core/camera_model.hpp"
#include "algorithms/core/error.hpp"
#include "algorithms/core/image_view.hpp"
#include "algorithms/core/point_cloud.hpp"
#include "algorithms/core/rigid_transform.hpp"
#include "algorithms/detection/box_centres.hpp"
#include "algorithms/detection/detection.hpp"
#include "algorithms/pipelines/bunch_survey/bunch_boxes.hpp"
#include "algorithms/pipelines/bunch_survey/close_viewpoint.hpp"
#include "algorithms/pipelines/stage_hooks.hpp"
#include "algorithms/registration/colour_grid_registration.hpp"
#include "algorithms/registration/depth_registration.hpp"

namespace pickline::pipelines {

struct BunchSurveyParams {
    registration::RegistrationParams registration{.gatherLabels = false};
    // Colour pixels per cell of the registered depth: 2 keeps a few cells per fruit at 1.4 m on a
    // 1280x720 colour image (a 35 mm litchi is about 23 px there). Pipeline choice.
    registration::ColourGridParams grid{.scale = 2};
    detection::BoxCentreParams centres;
    BunchBoxParams bunches;           // its maxFruits is the detection capacity
    ViewpointParams viewpoint;
    RigidTransform robotFromCamera;   // colour camera -> robot frame (identity: none configured)
};

// One bunch of the result: its boxes and order, and where to look at it from.
struct SurveyBunch {
    BunchBox box;
    CloseViewpoint viewpoint;
};

struct BunchSurveyReport {
    registration::RegistrationStats registration;
    registration::ColourGridStats grid;
    std::uint32_t detections = 0;     // given
    detection::BoxCentreStats centres;
    BunchBoxStats bunches;
    std::uint32_t clampedViewpoints = 0;
    bool partial = false;             // detections or bunches beyond a capacity were dropped
};

class BunchSurveyPipeline {
public:
    Status configure(const BunchSurveyParams& params, const CameraModel& depthCamera,
                     const CameraModel& colourCamera, const RigidTransform& colourFromDepth,
                     Arena& arena) noexcept;

    // depth: the depth camera's image; detections: in the colour image. The bunches are
    // bunches()[0 .. report.bunches.bunches), in picking order, until the next process().
    Expected<BunchSurveyReport> process(ConstDepthView depth, std::span<const detection::Detection> detections,
                                        const StageHooks& hooks = {}) noexcept;

    std::span<const SurveyBunch> bunches() const noexcept { return {bunches_.data(), count_}; }
    std::size_t capacity() const noexcept { return bunches_.size(); }
    // Fruit centres of the last frame (pixel = detection index), and each one's bunch id or
    // clustering::kNoise.
    const PointCloud& fruitCentres() const noexcept { return centres_; }
    std::span<const std::int32_t> fruitBunch() const noexcept { return boxes_.labels().first(centres_.size()); }

private:
    BunchSurveyParams params_{};
    registration::DepthRegistration registration_;
    registration::ColourGridRegistration grid_;
    detection::BoxCentres boxCentres_;
    BunchBoxes boxes_;
    PointCloud centres_;
    std::span<float> radius_;
    std::span<BunchBox> boxOut_;
    std::span<SurveyBunch> bunches_;
    std::size_t count_ = 0;
};

}  // namespace pickline::pipelines
