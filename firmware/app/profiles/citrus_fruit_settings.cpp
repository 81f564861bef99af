#include "firmware/app/profiles/citrus_fruit_settings.hpp"

namespace pickline {

namespace {

using S = CitrusFruitSettings;

constexpr EnumName kLocalisations[] = {
    {"sphere", static_cast<int>(pipelines::CitrusLocalisation::kSphere)},
    {"mean_extent", static_cast<int>(pipelines::CitrusLocalisation::kMeanExtent)},
};

constexpr KeySpec kKeys[] = {
    numberKey<&S::minDepth_mm>("min_depth_mm", 50, 20000, "mm", "nearer depth is dropped",
                               "D435i minimum range (the paper filters only far depth)"),
    numberKey<&S::maxDepth_mm>("max_depth_mm", 50, 20000, "mm", "depth filter: farther depth is dropped",
                               "citrus paper Sec. 2.2.1: 1800 mm"),
    numberKey<&S::pixelStride>("pixel_stride", 1, 8, "px",
                               "candidates from every n-th depth pixel in x and y",
                               "2: the uniform sampling the paper suggests for speed (Sec. 4); 1: every pixel, as its experiments"),
    numberKey<&S::dcQuantile>("dc_quantile", 0.001, 0.5, "",
                              "density peaks: d_c is this quantile of the pairwise distances",
                              "citrus paper Sec. 2.2.3: 2 % (Rodriguez & Laio)"),
    numberKey<&S::dcMax_mm>("dc_max_mm", 0, 1000, "mm",
                            "density peaks: d_c is at most this (0: the quantile alone)",
                            "beyond the paper: the 2 % quantile of a frame with many fruits merges touching ones"),
    numberKey<&S::rhoMin>("rho_min", 0, 100000, "", "density peaks: least density of a cluster centre",
                          "citrus paper Sec. 2.2.3: 3"),
    numberKey<&S::deltaMin_mm>("delta_min_mm", 0, 10000, "mm",
                               "density peaks: least distance of a centre to a denser point",
                               "citrus paper Sec. 2.2.3: 20"),
    numberKey<&S::kernelCutoff>("kernel_cutoff", 1, 10, "d_c", "density kernel cut off at this many d_c",
                                "3 d_c: dropped terms below 1.1 % each"),
    numberKey<&S::dcSamplePoints>("dc_sample_points", 2, 100000, "points",
                                  "points whose pairwise distances estimate d_c",
                                  "512: about 130 k pairs"),
    numberKey<&S::maxCandidates>("max_candidates", 16, 1000000, "points",
                                 "candidate points a frame may hold; more are dropped and reported",
                                 "about 15 fruits at 600 mm on a D435i"),
    numberKey<&S::minClusterPoints>("min_cluster_points", 4, 100000, "points",
                                    "smaller clusters are not fruit (no features are computed for them)",
                                    "pipeline choice"),
    numberKey<&S::duplicateShare>("duplicate_share", 0, 10, "radii",
                                  "an accepted fruit centred within this many radii of a larger one ... "
                                  "(0: every accepted cluster is reported)",
                                  "beyond the paper: a leaf across a fruit cuts it into two clusters"),
    numberKey<&S::duplicateResidual_mm>("duplicate_residual_mm", 0, 100, "mm",
                                        "... whose points lie this close (mean) to the larger one's sphere is a "
                                        "piece of it, not reported",
                                        "beyond the paper; a touching neighbour's points lie off that sphere"),
    pathKey<&S::svmPath>("svm_path", "RBF SVM that rejects false clusters (colour, HOG, VFH features); "
                                     "empty: every cluster of min_cluster_points is a fruit",
                         "tools/citrus/train_svm.py, citrus paper Sec. 2.2.4"),
    numberKey<&S::svmThreshold>("svm_threshold", -100, 100, "", "a cluster is a fruit when the SVM's decision "
                                                                "value exceeds this",
                                "0: the SVM's own boundary"),
    enumKey<&S::localisation>("localisation", kLocalisations,
                              "fruit centre and diameter: least-squares sphere, or mean and x-extent",
                              "mean_extent is citrus paper Sec. 2.2.5"),
};

constexpr SectionSpec kSection =
    sectionOf<S>("citrus_fruit", "citrus fruit pipeline (citrus paper Sec. 2.2)", kKeys);

}  // namespace

const SectionSpec& citrusFruitSection() { return kSection; }

pipelines::CitrusFruitParams citrusFruitParams(const Config& config, const CitrusFruitSettings& s) {
    pipelines::CitrusFruitParams p;
    p.registration.minDepth_mm = s.minDepth_mm;
    p.registration.maxDepth_mm = s.maxDepth_mm;
    p.pixelStride = s.pixelStride;
    p.clustering.dcQuantile = s.dcQuantile;
    p.clustering.dcMax_mm = s.dcMax_mm;
    p.clustering.rhoMin = s.rhoMin;
    p.clustering.deltaMin_mm = s.deltaMin_mm;
    p.clustering.kernelCutoff = s.kernelCutoff;
    p.clustering.dcSamplePoints = s.dcSamplePoints;
    p.clustering.maxPoints = s.maxCandidates;
    p.clustering.maxClusters = config.limits.maxClusters > 0 ? static_cast<std::size_t>(config.limits.maxClusters) : 64;
    p.minClusterPoints = s.minClusterPoints;
    p.duplicateShare = s.duplicateShare;
    p.duplicateResidual_mm = s.duplicateResidual_mm;
    p.svmThreshold = s.svmThreshold;
    p.localisation = s.localisation;
    return p;
}

}  // namespace pickline
