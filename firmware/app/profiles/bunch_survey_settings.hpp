// The [bunch_survey] section of the configuration: the far survey of the litchi long/close paper
// (detector model, depth window, DBSCAN, boxes, close-range viewpoint) as flat keys, and how they
// become the pipeline's parameters. The working range comes from [registration], the largest
// bunch count from [limits] max_clusters, the robot frame from [hand_eye].
#pragma once

#include <cstdint>
#include <string>

#include "algorithms/pipelines/bunch_survey/bunch_survey_pipeline.hpp"
#include "firmware/config/config.hpp"
#include "firmware/config/config_schema.hpp"

namespace pickline {

struct BunchSurveySettings {
    std::string detectorModel;            // ONNX, YOLOv5 layout; its card NAME.card.toml beside it
    std::uint32_t maxDetections = 256;    // detections kept per frame (the decoder's top-K)
    int gridScale = 2;                    // colour pixels per cell of the registered depth
    double windowFraction = 0.2;          // depth window side / box side
    std::uint32_t minDepthSamples = 3;
    detection::CentreDepth centre = detection::CentreDepth::kSurface;
    double eps_mm = 40.0;
    std::uint32_t minPts = 2;
    pipelines::BunchLinkage linkage = pipelines::BunchLinkage::kFixedEps;
    double touchTolerance_mm = 15.0;
    double boxPadding_mm = 0.0;
    double standoff_mm = 100.0;
    double minCentreDepth_mm = 100.0;
    double maxCentreDepth_mm = 400.0;
};

const SectionSpec& bunchSurveySection();

// The pipeline's parameters from the configuration; robotFromCamera is left to the caller.
pipelines::BunchSurveyParams bunchSurveyParams(const Config& config, const BunchSurveySettings& settings);

}  // namespace pickline
