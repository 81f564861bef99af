#include "firmware/app/profiles/bunch_survey_settings.hpp"

namespace pickline {

namespace {

using S = BunchSurveySettings;

constexpr EnumName kCentres[] = {
    {"surface", static_cast<int>(detection::CentreDepth::kSurface)},
    {"sphere_centre", static_cast<int>(detection::CentreDepth::kSphereCentre)},
};

constexpr EnumName kLinkages[] = {
    {"fixed_eps", static_cast<int>(pipelines::BunchLinkage::kFixedEps)},
    {"touching", static_cast<int>(pipelines::BunchLinkage::kTouching)},
};

constexpr KeySpec kKeys[] = {
    pathKey<&S::detectorModel>("detector_model",
                               "the YOLOv5-layout ONNX detector of single fruits; its card NAME.card.toml beside it "
                               "(kind = \"detection\", docs/models.md)",
                               "litchi long/close paper Sec. 2.4: YOLOv5 detects individual litchi"),
    numberKey<&S::maxDetections>("max_detections", 1, 4096, "detections",
                                 "detections kept per frame, highest scores first (the top-K cap)",
                                 "YOLOv5 max_det is 300; a far view of a tree holds a few hundred fruits"),
    numberKey<&S::gridScale>("grid_scale", 1, 8, "px",
                             "colour pixels per cell of the depth registered to colour",
                             "pipeline choice: 2 keeps several cells per litchi at 1.4 m on 1280x720"),
    numberKey<&S::windowFraction>("window_fraction", 0.01, 1, "",
                                  "side of the depth window around a box centre, as a fraction of the box",
                                  "pipeline choice; the paper reads the centre pixel"),
    numberKey<&S::minDepthSamples>("min_depth_samples", 1, 4096, "cells",
                                   "a detection needs this many valid depths in its window",
                                   "pipeline choice"),
    enumKey<&S::centre>("centre", kCentres,
                        "fruit point: the visible surface at the box centre, or moved back by the radius the "
                        "box gives",
                        "litchi long/close paper Sec. 2.4 takes the depth of the box centre (surface)"),
    numberKey<&S::eps_mm>("eps_mm", 1, 1000, "mm", "DBSCAN Eps over the fruit points",
                          "the paper sets it from the litchi size without a figure: two touching 40 mm fruits"),
    enumKey<&S::linkage>("linkage", kLinkages,
                         "bunch neighbours: fruit points within eps_mm (DBSCAN), or fruit spheres (radii from the "
                         "boxes) whose surfaces are at most touch_tolerance_mm apart",
                         "litchi long/close paper Sec. 2.4: DBSCAN with Eps from the fruit size (fixed_eps)"),
    numberKey<&S::touchTolerance_mm>("touch_tolerance_mm", 0, 999, "mm",
                                     "linkage = \"touching\": largest surface gap between two fruits of one bunch",
                                     "pipeline choice"),
    numberKey<&S::minPts>("min_pts", 1, 1000, "points",
                          "DBSCAN MinPts: a core point has more than this many points within Eps, itself included",
                          "pipeline choice (the paper gives no figure): three fruits make a bunch"),
    numberKey<&S::boxPadding_mm>("box_padding_mm", 0, 999, "mm", "margin around a bunch's fruit points in its boxes",
                                 "the paper boxes the cluster's points: 0"),
    numberKey<&S::standoff_mm>("standoff_mm", 0, 2000, "mm",
                               "close-range viewpoint: this far in front of the bunch's box, level with its top",
                               "litchi long/close paper Sec. 3.3.3: 100 mm"),
    numberKey<&S::minCentreDepth_mm>("min_centre_depth_mm", 0, 5000, "mm",
                                     "close-range viewpoint: the bunch centre at least this far from it",
                                     "paper Sec. 3.2.2 (3): the camera's operating range, no figure; pipeline choice"),
    numberKey<&S::maxCentreDepth_mm>("max_centre_depth_mm", 1, 5000, "mm",
                                     "close-range viewpoint: the bunch centre at most this far from it",
                                     "paper Sec. 3.2.2 (3): the camera's operating range, no figure; pipeline choice"),
};

constexpr SectionSpec kSection = sectionOf<S>(
    "bunch_survey", "litchi far survey: fruit detector, bunches, picking order, close-range viewpoints "
                    "(litchi long/close paper Sec. 2.4, 3.2)",
    kKeys);

}  // namespace

const SectionSpec& bunchSurveySection() { return kSection; }

pipelines::BunchSurveyParams bunchSurveyParams(const Config& config, const BunchSurveySettings& s) {
    pipelines::BunchSurveyParams p;
    p.registration.minDepth_mm = config.registration.minDepth_mm;
    p.registration.maxDepth_mm = config.registration.maxDepth_mm;
    p.grid.scale = s.gridScale;
    p.centres.windowFraction = static_cast<float>(s.windowFraction);
    p.centres.minSamples = s.minDepthSamples;
    p.centres.centre = s.centre;
    p.bunches.dbscan.eps_mm = static_cast<float>(s.eps_mm);
    p.bunches.dbscan.minPts = s.minPts;
    p.bunches.linkage = s.linkage;
    p.bunches.touchTolerance_mm = static_cast<float>(s.touchTolerance_mm);
    p.bunches.boxPadding_mm = static_cast<float>(s.boxPadding_mm);
    p.bunches.maxFruits = s.maxDetections;
    p.bunches.maxBunches = config.limits.maxClusters > 0 ? static_cast<std::size_t>(config.limits.maxClusters) : 64;
    p.viewpoint.standoff_mm = static_cast<float>(s.standoff_mm);
    p.viewpoint.minCentreDepth_mm = static_cast<float>(s.minCentreDepth_mm);
    p.viewpoint.maxCentreDepth_mm = static_cast<float>(s.maxCentreDepth_mm);
    return p;
}

}  // namespace pickline
