#include "firmware/app/segmenters/gmm_settings.hpp"

namespace pickline {

namespace {

using S = GmmSettings;

constexpr KeySpec kKeys[] = {
    pathKey<&S::path>("path", "segmenter gmm: the trained parameter file (models/gmm/<crop>.gmm)",
                      "tools/gmm/train_gmm.py"),
    numberKey<&S::posteriorThreshold>("posterior_threshold", 0.001, 0.999, "",
                                      "a pixel is fruit when p(fruit | RGB) is at least this",
                                      "citrus paper Sec. 2.2.2: 0.2"),
    numberKey<&S::lutBits>("lut_bits", 4, 8, "bits",
                           "bits per channel of the lookup table built at start-up (8: exact)",
                           "6: 256 KiB, error measured in models/gmm/README.md"),
};

constexpr SectionSpec kSection =
    sectionOf<S>("gmm", "GMM-Bayes colour segmenter (citrus paper Sec. 2.2.2)", kKeys);

}  // namespace

const SectionSpec& gmmSection() { return kSection; }

}  // namespace pickline
