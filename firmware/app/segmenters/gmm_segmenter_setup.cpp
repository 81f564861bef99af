// makeGmmSegmenterFor: the GMM-Bayes segmenter from the [gmm] section, at start-up.
#include <fstream>
#include <iterator>
#include <memory>
#include <string>

#include "algorithms/segmentation/gmm/gmm_segmenter.hpp"
#include "firmware/app/segmenter_registry.hpp"

namespace pickline {

Expected<std::unique_ptr<Segmenter>> makeGmmSegmenterFor(const Config& config, const ProfileSettings& settings) {
    const GmmSettings& gmm = settings.gmm;
    if (gmm.path.empty()) {
        return PICKLINE_FAIL(ErrorCode::kNotFound,
                             "%s: pipeline.segmenter = \"gmm\" needs gmm.path, the trained parameter file "
                             "(e.g. models/gmm/citrus.gmm)",
                             config.sourceName.c_str());
    }
    std::ifstream in(gmm.path, std::ios::binary);
    if (!in) {
        return PICKLINE_FAIL(ErrorCode::kNotFound, "gmm.path %s: cannot open the GMM parameter file",
                             gmm.path.c_str());
    }
    const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    if (in.bad()) {
        return PICKLINE_FAIL(ErrorCode::kIo, "gmm.path %s: read failed", gmm.path.c_str());
    }
    auto model = segmentation::parseGmmModel(text, gmm.path.c_str());
    if (!model) return std::unexpected(model.error());
    auto seg = segmentation::GmmSegmenter::create(
        *model, {.posteriorThreshold = gmm.posteriorThreshold, .lutBits = gmm.lutBits});
    if (!seg) return std::unexpected(seg.error());
    return std::unique_ptr<Segmenter>(std::make_unique<segmentation::GmmSegmenter>(std::move(*seg)));
}

}  // namespace pickline
