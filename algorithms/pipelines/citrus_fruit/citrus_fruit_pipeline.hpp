// The citrus fruit pipeline (citrus paper Sec. 2.2), from the colour label map (GMM-Bayes
// segmentation, Sec. 2.2.2, run by the frame loop's segmenter) and the depth image to one
// FruitPose (centre, radius) per fruit:
//
//   registration   depth -> colour labels and XYZ per depth pixel; the depth filter (Sec. 2.2.1,
//                  1800 mm) is the registration's far limit
//   candidates     depth pixels (every pixelStride-th in x and y) whose aligned label is fruit:
//                  the candidate set Omega_c
//   clustering     density peaks (Sec. 2.2.3, clustering/density_peaks.hpp), d_c capped at
//                  clustering.dcMax_mm (beyond the paper; see README.md)
//   features       per cluster of at least minClusterPoints points (Sec. 2.2.4.1), 366 values:
//                  mean RGB of its points' colour pixels (3), HOG of its colour bounding box
//                  scaled to 32x32 (324, hog_descriptor.hpp), viewpoint and point-pair angle
//                  histograms from normals on the depth grid (39, viewpoint_histograms.hpp)
//   classification the RBF SVM (Sec. 2.2.4.2, rbf_svm.hpp) keeps clusters whose decision value
//                  exceeds svmThreshold; without a model every cluster of minClusterPoints is kept
//   localisation   the paper's centre (mean of the cluster) and diameter (x-extent) (Sec. 2.2.5),
//                  or the least-squares sphere (sphere_fit.hpp, the paper's suggested
//                  improvement, Sec. 4); selectable. A sphere that does not fit the seen cap
//                  (centre in front of the cap's mean or more than a radius from it, radius far
//                  from the cap's half-width) is replaced by the cap's mean moved back along the
//                  viewing ray by half the x-extent radius
//
//   duplicates     beyond the paper: an accepted cluster whose fruit centre lies near a larger
//                  accepted cluster's fruit (duplicateShare of its radius) and whose points lie on
//                  that fruit's sphere (duplicateResidual_mm) is a piece of it and is dropped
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
#include "algorithms/pipelines/citrus_fruit/hog_descriptor.hpp"
#include "algorithms/pipelines/citrus_fruit/rbf_svm.hpp"
#include "algorithms/pipelines/citrus_fruit/sphere_fit.hpp"
#include "algorithms/pipelines/citrus_fruit/viewpoint_histograms.hpp"
#include "algorithms/registration/colour_projection.hpp"
#include "algorithms/pipelines/stage_hooks.hpp"
#include "algorithms/registration/depth_registration.hpp"

namespace pickline::pipelines {

enum class CitrusLocalisation : std::uint8_t {
    kSphere,      // least-squares sphere: centre and diameter
    kMeanExtent,  // citrus paper Sec. 2.2.5: mean of the cluster, diameter = x-extent
};

// The per-cluster feature vector: mean RGB, HOG, viewpoint histograms.
inline constexpr std::size_t kCitrusFeatureSize = 3 + HogDescriptor::kSize + ViewpointHistograms::kSize;  // 366

struct CitrusFruitParams {
    registration::RegistrationParams registration{.minDepth_mm = 200.0, .maxDepth_mm = 1800.0};
    int pixelStride = 2;                    // candidates from every n-th depth pixel in x and y (paper Sec. 4)
    // Paper's density peaks (2 % quantile, rho_min 3, delta_min 20), d_c capped at 6 mm (beyond the
    // paper: the quantile merges touching neighbours; 0 restores the quantile alone).
    clustering::DensityPeaksParams clustering{.dcMax_mm = 6.0};
    std::uint32_t minClusterPoints = 12;    // smaller clusters are not fruit; the SVM judges the rest
    double duplicateShare = 2.0;            // an accepted fruit centred within this share of a larger
                                            // accepted fruit's radius ...; 0: kept
    double duplicateResidual_mm = 5.0;      // ... whose points lie this close (mean) to that fruit's
                                            // sphere is a piece of it
    const RbfSvm* svm = nullptr;            // not owned; null: no classification
    double svmThreshold = 0.0;              // decision value above which a cluster is a fruit
    NormalParams normals;                   // stride set to pixelStride at configure time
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
    std::uint32_t rejected = 0;             // classified as not fruit by the SVM
    std::uint32_t duplicates = 0;           // accepted pieces of a larger accepted cluster's fruit
    std::uint32_t sphereFallbacks = 0;      // kSphere: fits that failed, mean/extent used
    std::uint32_t fruits = 0;
    std::uint32_t fruitOverflow = 0;        // fruits beyond the output span
};

// One cluster of at least minClusterPoints points, as the last process() saw it.
struct CitrusCluster {
    float centre_mm[3] = {0.0f, 0.0f, 0.0f};  // mean of its points
    std::uint32_t points = 0;
    std::uint32_t first = 0;                   // its points: candidate indices from clusterPoints_[first]
    std::uint32_t withNormal = 0;
    double decision = 0.0;                     // SVM decision value (0 without a model)
    bool accepted = false;                     // by the SVM
    bool duplicate = false;                    // accepted, but a piece of a larger accepted cluster's fruit
    FruitPose fruit;                           // its localisation, also when rejected
};

class CitrusFruitPipeline {
public:
    Status configure(const CitrusFruitParams& params, const CameraModel& depthCamera,
                     const CameraModel& colourCamera, const RigidTransform& colourFromDepth,
                     Arena& arena) noexcept;

    // depth: the depth camera's image; colour: the colour image; colourLabels: classes per colour
    // pixel (fruit = 1). Fruits go to fruits[0 .. report.fruits).
    Expected<CitrusFruitReport> process(ConstDepthView depth, ConstColourView colour, ConstLabelView colourLabels,
                                        std::span<FruitPose> fruits, const StageHooks& hooks = {}) noexcept;

    // The clusters of the last process() that had minClusterPoints points, and their features
    // (kCitrusFeatureSize values each, same order).
    std::span<const CitrusCluster> clusters() const noexcept { return {clusters_.data(), clusterCount_}; }
    std::span<const float> features(std::size_t cluster) const noexcept {
        return {features_.data() + cluster * kCitrusFeatureSize, kCitrusFeatureSize};
    }

    const PointCloud& candidates() const noexcept { return cloud_; }
    std::span<const std::int32_t> clusterLabels() const noexcept { return {labels_.data(), cloud_.size()}; }
    ConstLabelView alignedLabels() const noexcept { return registration_.alignedLabels(); }

private:
    void gatherCandidates(CitrusFruitReport& report) noexcept;
    void groupClusters(std::uint32_t clusters) noexcept;
    // Mean distance of the points to the fruit's sphere surface.
    double meanResidual(std::span<const std::uint32_t> idx, const FruitPose& fruit) const noexcept;
    void describe(ConstColourView colour, std::span<const std::uint32_t> idx, float* out,
                  CitrusCluster& cluster) noexcept;
    // kSphere: the checked sphere into pose (true), or the fallback from the mean and the x-extent
    // radius pose holds on entry (false).
    bool locateSphere(std::span<const std::uint32_t> idx, const double mean[3], FruitPose& pose) noexcept;
    void localise(std::uint32_t clusters, ConstColourView colour, std::span<FruitPose> fruits,
                  CitrusFruitReport& report) noexcept;

    CitrusFruitParams params_{};
    registration::DepthRegistration registration_;
    clustering::DensityPeaks clustering_;
    PointCloud cloud_;
    std::span<std::int32_t> labels_;
    std::span<std::uint32_t> clusterStart_;   // maxClusters + 1
    std::span<std::uint32_t> clusterPoints_;  // point indices grouped by cluster
    std::span<double> residuals_;
    std::span<std::uint8_t> keep_;
    std::span<CitrusCluster> clusters_;
    std::span<float> features_;
    std::size_t clusterCount_ = 0;
    HogDescriptor hog_;
    registration::ColourProjection projection_;
    float rotation_[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    float translation_[3] = {0, 0, 0};
};

}  // namespace pickline::pipelines
