// The [stem_close] section of the configuration: the close shot of the litchi long/close paper
// (Sec. 2.5, 3.3.3) as flat keys, and how they become the instance source's and the pipeline's
// parameters. Its working range is its own (the camera is about 100 mm from the bunch), not
// [registration]'s.
#pragma once

#include <cstdint>

#include "algorithms/pipelines/stem_close/stem_close_pipeline.hpp"
#include "algorithms/segmentation/label_instances.hpp"
#include "firmware/config/config.hpp"
#include "firmware/config/config_schema.hpp"

namespace pickline {

struct StemCloseSettings {
    double minDepth_mm = 60.0;
    double maxDepth_mm = 600.0;
    int gridScale = 2;
    pipelines::CentreRule centreRule = pipelines::CentreRule::kCentreLine;
    std::uint32_t minBunchArea_px = 200;
    std::uint32_t minForkArea_px = 20;
    std::uint32_t maxBunches = 32;
    std::uint32_t maxForks = 64;
    std::uint32_t minStemPixels = 50;
    int maxStemWidth_px = 640;
    int maxStemHeight_px = 720;
    int maxSpurLength_px = 24;
    bool prune = true;
    std::uint32_t minLineSupport = 10;
    double referenceWindow = 0.5;
    std::uint32_t minDepthSamples = 3;
    double referenceBand_mm = 10.0;
    bool stemTilt = true;
    double maxLean = 1.0;
};

const SectionSpec& stemCloseSection();

pipelines::StemCloseParams stemCloseParams(const StemCloseSettings& settings);
segmentation::LabelInstancesParams stemCloseInstanceParams(const StemCloseSettings& settings);

}  // namespace pickline
