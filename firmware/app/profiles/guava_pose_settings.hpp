// The [guava_pose] section of the configuration: the guava paper's parameters as flat keys, and
// how they become the pipeline's parameters. The working range comes from [registration], the
// largest fruit count from [limits] max_fruits.
#pragma once

#include <cstdint>

#include "algorithms/pipelines/guava_pose/guava_pose_pipeline.hpp"
#include "firmware/config/config.hpp"
#include "firmware/config/config_schema.hpp"

namespace pickline {

struct GuavaPoseSettings {
    double clusterTolerance_mm = 4.0;         // guava paper Sec. 2.2.2
    std::uint32_t minFruitPoints = 50;        // smaller clusters are noise
    std::uint32_t maxFruitPoints = 65536;     // capacity: fruit points per frame
    pipelines::FruitCentreMethod centre = pipelines::FruitCentreMethod::kSphereFit;
    double minRadius_mm = 10.0;
    double maxRadius_mm = 90.0;
    double sphereInlier_mm = 5.0;
    std::uint32_t sphereIterations = 200;
    double mergeFraction = 0.6;
    double mergeOnSphere = 0.8;
    double minConfidence = 0.6;
    double minFacing = 0.3;
    std::uint32_t maxBranchPoints = 16384;
    double segmentInlier_mm = 15.0;           // guava paper Sec. 2.2.3 Step 1
    std::uint32_t segmentIterations = 4000;   // guava paper Sec. 2.2.3 Step 2
    std::uint32_t segmentMinInliers = 40;     // guava paper Sec. 2.2.3 Step 2
    bool segmentRefit = true;
    double segmentConfidence = 0.999;         // early stop of the draws; 0: all of them
    double segmentMaxGap_mm = 100.0;          // segments end at gaps longer than this; 0: none
    std::uint32_t maxSegments = 64;
    std::uint32_t seed = 1;
    pipelines::MotherBranchDistance branchDistance = pipelines::MotherBranchDistance::kSegment;
    double maxBranchDistance_mm = 150.0;
    bool motherBranchAbove = false;
};

const SectionSpec& guavaPoseSection();

// The pipeline's parameters from the configuration.
pipelines::GuavaPoseParams guavaPoseParams(const Config& config, const GuavaPoseSettings& settings);

}  // namespace pickline
