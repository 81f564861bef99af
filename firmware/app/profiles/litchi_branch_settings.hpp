// The [litchi_branch] section of the configuration: the litchi paper's parameters as flat keys,
// and how they become the pipeline's parameters. The working range comes from [registration].
#pragma once

#include <cstdint>

#include "algorithms/pipelines/litchi_branch/litchi_branch_pipeline.hpp"
#include "firmware/config/config.hpp"
#include "firmware/config/config_schema.hpp"

namespace pickline {

struct LitchiBranchSettings {
    pipelines::LitchiBranchGeometry geometry = pipelines::LitchiBranchGeometry::kColourGrid;
    int gridScale = 2;                    // colour_grid: colour pixels per grid cell side
    bool removeThickBranches = true;      // main branches are labelled twig too; see the pipeline
    double thickCoreHalfWidth_mm = 5.0;   // twigs are at most 6 mm thick, main branches 18 mm
    bool pointsAlongTwig = true;          // colour_grid: depth carried along each skeleton path
    double pointSpacing_mm = 2.0;
    double depthOutlier_mm = 12.0;
    double minPathLength_mm = 30.0;       // shorter skeleton regions (stalk pieces) give no points
    int fruitSeedRadius_cells = 6;        // 0: no depth seeds from the bunch a twig bears
    int fruitWindow_px = 0;               // 0: the paper's 7x7 at depth resolution, per geometry
    int holeFillConnectivity = 4;         // imfill's 2-D default (paper ref. [45])
    int maxSpurLength_px = 0;             // 0: 10 px at depth resolution, per geometry
    int burrRounds = 8;
    int minComponentLength_px = 0;
    clustering::CoreRule coreRule = clustering::CoreRule::kGreaterThan;  // paper: "greater than"
    std::uint32_t maxK = 100;             // K-ANN list length; the paper's run ends at K = 52
    std::uint32_t stableRunLength = 5;    // paper Sec. II-B-3: "the same five times in a row"
    double knnCell_mm = 40.0;             // k-NN grid cell: speed only
    std::uint32_t maxSkeletonPoints = 8192;
    std::uint32_t minLineSupport = 10;
    double pickingOffset_mm = 0.0;        // from the upper end toward the bunch
    // Line acceptance after PCA (line_acceptance.hpp); defaults measured on tuning scenes.
    double minLineContribution = 0.8;     // first component's share; the paper averages 0.7866
    double minLineLength_mm = 30.0;
    double maxLineLength_mm = 250.0;      // 0: no limit
    double fruitAtLowerEnd_mm = 40.0;     // 0: no fruit check at the lower end
    int minFruitSamples = 10;             // fruit depth samples needed within that distance
    skeleton::PruningScanOrder pruningOrder = skeleton::PruningScanOrder::kColumnMajor;
};

const SectionSpec& litchiBranchSection();

// The pipeline's parameters from the configuration.
pipelines::LitchiBranchParams litchiBranchParams(const Config& config,
                                                 const LitchiBranchSettings& settings);

}  // namespace pickline
