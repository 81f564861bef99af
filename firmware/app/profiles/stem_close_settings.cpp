#include "firmware/app/profiles/stem_close_settings.hpp"

namespace pickline {

namespace {

using S = StemCloseSettings;

constexpr EnumName kRules[] = {
    {"centre_line", static_cast<int>(pipelines::CentreRule::kCentreLine)},
    {"image_centre", static_cast<int>(pipelines::CentreRule::kImageCentre)},
};

constexpr KeySpec kKeys[] = {
    numberKey<&S::minDepth_mm>("min_depth_mm", 0, 5000, "mm",
                               "close-shot working range: nearer depth is none",
                               "pipeline choice around the paper's 100 mm viewpoint (Sec. 3.3.3)"),
    numberKey<&S::maxDepth_mm>("max_depth_mm", 1, 5000, "mm",
                               "close-shot working range: farther depth is none",
                               "pipeline choice around the paper's 100 mm viewpoint (Sec. 3.3.3)"),
    numberKey<&S::gridScale>("grid_scale", 1, 8, "px",
                             "colour pixels per cell of the depth registered to colour",
                             "pipeline choice: tens of cells on a bifurcate stem at 100 mm"),
    enumKey<&S::centreRule>(
        "centre_rule", kRules,
        "the bunch worked on: mask centre nearest the screen's vertical centre line, or "
        "nearest the image centre",
        "litchi long/close paper Sec. 3.3.3 step 2 (centre line); Sec. 2.5 (image centre)"),
    numberKey<&S::minBunchArea_px>(
        "min_bunch_area_px", 1, 1e7, "px", "label-map bunch pieces smaller than this are noise",
        "pipeline choice: a bunch at 100 mm is tens of thousands of pixels"),
    numberKey<&S::minForkArea_px>(
        "min_fork_area_px", 1, 1e7, "px",
        "label-map bifurcate-stem pieces smaller than this are noise",
        "pipeline choice: a bifurcate stem at 100 mm is hundreds of pixels"),
    numberKey<&S::maxBunches>("max_bunches", 1, 4096, "instances", "bunch instances kept per frame",
                              "capacity; more are counted as dropped"),
    numberKey<&S::maxForks>("max_forks", 1, 4096, "instances",
                            "bifurcate-stem instances kept per frame",
                            "capacity; more are counted as dropped"),
    numberKey<&S::minStemPixels>("min_stem_pixels", 1, 1e7, "px",
                                 "a fruit-bearing stem mask smaller than this is empty",
                                 "pipeline choice: a 4 mm stem at 100-200 mm is 20-40 px wide"),
    numberKey<&S::maxStemWidth_px>(
        "max_stem_width_px", 1, 16384, "px",
        "widest box of the fruit-bearing stem the line stages take (memory is sized by it)",
        "pipeline choice: a stem leaning less than 45 degrees at 100-150 mm"),
    numberKey<&S::maxStemHeight_px>(
        "max_stem_height_px", 1, 16384, "px",
        "tallest box of the fruit-bearing stem the line stages take",
        "pipeline choice: a 30-80 mm stem at 100-150 mm is 180-730 px at f = 910 px"),
    numberKey<&S::maxSpurLength_px>("max_spur_length_px", 0, 10000, "px",
                                    "skeleton spurs shorter than this are burrs",
                                    "pipeline choice: about the stem's width at close range"),
    boolKey<&S::prune>("prune",
                       "prune the skeleton at branch points to one path before the line fit",
                       "pipeline choice (the litchi branch paper's pruning, Sec. II-B-2)"),
    numberKey<&S::minLineSupport>("min_line_support", 2, 100000, "px",
                                  "skeleton pixels a line needs", "pipeline choice"),
    numberKey<&S::referenceWindow>(
        "reference_window", 0.01, 1, "",
        "depth reference window around the main fork's centre, as a fraction of its box",
        "pipeline choice; the paper takes the fork's centre point (Sec. 2.5)"),
    numberKey<&S::minDepthSamples>("min_depth_samples", 1, 16384, "cells",
                                   "valid depths on the main fork the reference point needs",
                                   "pipeline choice"),
    numberKey<&S::referenceBand_mm>(
        "reference_band_mm", 0.1, 1000, "mm",
        "depth band of the main fork's front surface whose median is the reference depth",
        "pipeline choice: a 2.4-5 mm stem plus depth noise; what shows between the daughters "
        "lies behind"),
    boolKey<&S::stemTilt>("stem_tilt",
                          "tilt the line with the stem's lean measured on the stem mask's depth "
                          "(false: the paper's flat line at the reference depth)",
                          "pipeline choice"),
    numberKey<&S::maxLean>("max_lean", 0.01, 100, "",
                           "largest lean (depth change per unit of height) a stem sample may give",
                           "pipeline choice: the scene generator leans stems up to 0.3"),
};

constexpr SectionSpec kSection = sectionOf<S>(
    "stem_close",
    "litchi close shot: the fruit-bearing stem's point + line from bunch and bifurcate-stem "
    "instances (litchi long/close paper Sec. 2.5, 3.3.3)",
    kKeys);

}  // namespace

const SectionSpec& stemCloseSection() {
    return kSection;
}

pipelines::StemCloseParams stemCloseParams(const StemCloseSettings& s) {
    pipelines::StemCloseParams p;
    p.registration.minDepth_mm = s.minDepth_mm;
    p.registration.maxDepth_mm = s.maxDepth_mm;
    p.grid.scale = s.gridScale;
    p.centreRule = s.centreRule;
    p.stemMask.minPixels = s.minStemPixels;
    p.maxStemWidth_px = s.maxStemWidth_px;
    p.maxStemHeight_px = s.maxStemHeight_px;
    p.line.burrs.maxSpurLength = s.maxSpurLength_px;
    p.line.prune = s.prune;
    p.line.minSupport = s.minLineSupport;
    p.referenceWindow = static_cast<float>(s.referenceWindow);
    p.minDepthSamples = s.minDepthSamples;
    p.referenceBand_mm = static_cast<float>(s.referenceBand_mm);
    p.stemTilt = s.stemTilt;
    p.maxLean = static_cast<float>(s.maxLean);
    return p;
}

segmentation::LabelInstancesParams stemCloseInstanceParams(const StemCloseSettings& s) {
    segmentation::LabelInstancesParams p;
    p.minBunchArea = s.minBunchArea_px;
    p.minForkArea = s.minForkArea_px;
    p.maxBunches = s.maxBunches;
    p.maxForks = s.maxForks;
    return p;
}

}  // namespace pickline
