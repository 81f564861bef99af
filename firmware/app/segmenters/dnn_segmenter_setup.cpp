// makeDnnSegmenterFor: the OpenCV dnn segmenter from pipeline.model_path (its card beside it), at
// start-up; every check of the card and the model happens here (DnnSegmenter::load).
#include <memory>

#include "algorithms/segmentation/dnn/dnn_segmenter.hpp"
#include "firmware/app/segmenter_registry.hpp"

namespace pickline {

Expected<std::unique_ptr<Segmenter>> makeDnnSegmenterFor(const Config& config, const ProfileSettings&) {
    const std::string& path = config.pipeline.modelPath;
    if (path.empty()) {
        return PICKLINE_FAIL(ErrorCode::kNotFound,
                             "%s: pipeline.segmenter = \"dnn\" needs pipeline.model_path, the ONNX model with its "
                             "card beside it (docs/models.md)",
                             config.sourceName.c_str());
    }
    auto seg = segmentation::DnnSegmenter::load(path);
    if (!seg) return std::unexpected(seg.error());
    return std::unique_ptr<Segmenter>(std::make_unique<segmentation::DnnSegmenter>(std::move(*seg)));
}

}  // namespace pickline
