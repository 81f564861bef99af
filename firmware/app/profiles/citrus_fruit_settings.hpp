// The [citrus_fruit] section of the configuration: the citrus paper's parameters (Sec. 2.2) as
// flat keys, and how they become the pipeline's parameters. The depth filter is this section's
// own (the paper's 1800 mm), not [registration]'s litchi working range.
#pragma once

#include <cstdint>
#include <string>

#include "algorithms/pipelines/citrus_fruit/citrus_fruit_pipeline.hpp"
#include "firmware/config/config.hpp"
#include "firmware/config/config_schema.hpp"

namespace pickline {

struct CitrusFruitSettings {
    double minDepth_mm = 200.0;           // D435i minimum range
    double maxDepth_mm = 1800.0;          // citrus paper Sec. 2.2.1
    int pixelStride = 2;                  // uniform sampling, citrus paper Sec. 4
    double dcQuantile = 0.02;             // citrus paper Sec. 2.2.3
    double dcMax_mm = 6.0;                // beyond the paper: d_c at most this; 0: the quantile alone
    double rhoMin = 3.0;                  // citrus paper Sec. 2.2.3
    double deltaMin_mm = 20.0;            // citrus paper Sec. 2.2.3
    double kernelCutoff = 3.0;
    std::uint32_t dcSamplePoints = 512;
    std::uint32_t maxCandidates = 30000;
    std::uint32_t minClusterPoints = 12;
    double duplicateShare = 2.0;          // beyond the paper: pieces of one fruit reported once
    double duplicateResidual_mm = 5.0;
    std::string svmPath;                  // models/citrus/citrus-svm.txt; empty: no classification
    double svmThreshold = 0.0;
    pipelines::CitrusLocalisation localisation = pipelines::CitrusLocalisation::kSphere;
};

const SectionSpec& citrusFruitSection();

pipelines::CitrusFruitParams citrusFruitParams(const Config& config, const CitrusFruitSettings& settings);

}  // namespace pickline
