// The citrus fruit pipeline (citrus paper Sec. 2.2), from the colour label map (GMM-Bayes
// segmentation, Sec. 2.2.2, run by the frame loop's segmenter) and the depth image to one
// FruitPose (centre, radius) per fruit:
//
//   registration   depth -> colour labels and XYZ per depth pixel; the depth filter (Sec. 2.2.1,
//                  1800 mm) is the registration's far limit
//   candidates     depth pixels (every pixelStride-th in x and y) whose aligned label is fruit:
//                  the candidate set Omega_c
//   clustering     density peaks (Sec. 2.2.3, clustering/density_peaks.hpp)
//   localisation   per cluster of at least minClusterPoints points: the paper's centre (mean of
//                  the cluster) and diameter (x-extent) (Sec. 2.2.5), or the least-squares sphere
//                  (sphere_fit.hpp); selectable
//
// Not yet here: the SVM that rejects false clusters from colour, HOG and VFH features
// (Sec. 2.2.4); until then a cluster is a fruit when it has minClusterPoints points.
//
// configure() carves every buffer; process() never allocates.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "algorithms/clustering/density_peaks.hpp"
#include "algorithms/core/arena.hpp"
#include "algorithms/core/camera_model.hpp"
#include "algorithms/core/error.hpp"
#include "algorithms/core/image_view.hpp"
#include "algorithms/core/point_cloud.hpp"
#include "algorithms/core/rigid_transform.hpp"
#include "algorithms/core/targets.hpp"
#include "algorithms/pipelines/citrus_fruit/sphere_fit.hpp"
#include "algorithms/pipelines/stage_hooks.hpp"
#include "algorithms/registration/depth_registration.hpp"

namespace pickline::pipelines {

enum class CitrusLocalisation : std::uint8_t {
    kSphere,      // least-squares sphere: centre and diameter
    kMeanExtent,  // citrus paper Sec. 2.2.5: mean of the cluster, diameter = x-extent
};

struct CitrusFruitParams {
    registration::RegistrationParams registration{.minDepth_mm = 200.0, .maxDepth_mm = 1800.0};
    int pixelStride = 1;                    // candidates from every n-th depth pixel in x and y
    clustering::DensityPeaksParams clustering;
    std::uint32_t minClusterPoints = 30;    // smaller clusters are not fruit
    CitrusLocalisation localisation = CitrusLocalisation::kSphere;
    SphereFitParams sphere;
    double minRadius_mm = 10.0;             // sphere fits outside [min, max] fall back to mean/extent
    double maxRadius_mm = 80.0;
};

struct CitrusFruitReport {
    registration::RegistrationStats registration;
    std::uint32_t candidates = 0;           // points of Omega_c
    std::uint32_t candidateOverflow = 0;    // candidates dropped: the cloud was full
    clustering::DensityPeaksResult clustering;
    std::uint32_t smallClusters = 0;        // below minClusterPoints
    std::uint32_t sphereFallbacks = 0;      // kSphere: fits that failed, mean/extent used
    std::uint32_t fruits = 0;
    std::uint32_t fruitOverflow = 0;        // fruits beyond the output span
};

class CitrusFruitPipeline {
public:
    Status configure(const CitrusFruitParams& params, const CameraModel& depthCamera,
                     const CameraModel& colourCamera, const RigidTransform& colourFromDepth,
                     Arena& arena) noexcept;

    // depth: the depth camera's image; colourLabels: classes per colour pixel (fruit = 1).
    // Fruits go to fruits[0 .. report.fruits).
    Expected<CitrusFruitReport> process(ConstDepthView depth, ConstLabelView colourLabels,
                                        std::span<FruitPose> fruits, const StageHooks& hooks = {}) noexcept;

    const PointCloud& candidates() const noexcept { return cloud_; }
    std::span<const std::int32_t> clusterLabels() const noexcept { return {labels_.data(), cloud_.size()}; }
    ConstLabelView alignedLabels() const noexcept { return registration_.alignedLabels(); }

private:
    void gatherCandidates(CitrusFruitReport& report) noexcept;
    void localise(std::uint32_t clusters, std::span<FruitPose> fruits, CitrusFruitReport& report) noexcept;

    CitrusFruitParams params_{};
    registration::DepthRegistration registration_;
    clustering::DensityPeaks clustering_;
    PointCloud cloud_;
    std::span<std::int32_t> labels_;
    std::span<std::uint32_t> clusterStart_;   // maxClusters + 1
    std::span<std::uint32_t> clusterPoints_;  // point indices grouped by cluster
    std::span<double> residuals_;
    std::span<std::uint8_t> keep_;
};

}  // namespace pickline::pipelines
