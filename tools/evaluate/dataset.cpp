#include "tools/evaluate/dataset.hpp"

namespace pickline {

const DatasetFrame* Dataset::find(std::int64_t index) const {
    for (const DatasetFrame& f : frames) {
        if (f.index == index) return &f;
    }
    return nullptr;
}

Expected<Dataset> loadDataset(const std::string& dir) {
    auto manifest = readManifest(dir);
    if (!manifest) return std::unexpected(manifest.error());
    Dataset data;
    data.dir = dir;
    data.manifest = std::move(*manifest);
    for (const ReplayFrameEntry& entry : data.manifest.frames) {
        DatasetFrame frame;
        frame.index = entry.index;
        frame.colour = entry.colour;
        frame.labels = entry.labels;
        if (!entry.truth.empty()) {
            const std::string path = data.path(entry.truth);
            auto truth = readTruthFile(path);
            if (!truth) return std::unexpected(truth.error());
            if (truth->frame != entry.index) {
                return PICKLINE_FAIL(ErrorCode::kFormat,
                                     "%s: frame: %lld, but the manifest lists it as frame %d",
                                     path.c_str(), static_cast<long long>(truth->frame),
                                     entry.index);
            }
            frame.truth = std::move(*truth);
        }
        data.frames.push_back(std::move(frame));
    }
    return data;
}

}  // namespace pickline
