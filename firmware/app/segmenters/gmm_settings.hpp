// The [gmm] section of the configuration: the GMM-Bayes colour segmenter's parameter file and its
// posterior threshold (citrus paper Sec. 2.2.2), used when pipeline.segmenter = "gmm".
#pragma once

#include <string>

#include "firmware/config/config_schema.hpp"

namespace pickline {

struct GmmSettings {
    std::string path;                 // models/gmm/<crop>.gmm (tools/gmm/train_gmm.py)
    double posteriorThreshold = 0.2;  // citrus paper Sec. 2.2.2
    int lutBits = 6;                  // bits per channel of the start-up lookup table
};

const SectionSpec& gmmSection();

}  // namespace pickline
