// Instances from a semantic label map (instances.hpp): the litchi close view's classes split into
// 8-connected components (morphology/connected_components.hpp).
//
// A bunch is a component of the bunch classes, by default bunch (4) and bifurcate stem (5): the
// bunch mask of the paper holds the whole bunch with its stems, and a label map paints the fork's
// pixels 5, so without them every fork would cut a hole in its bunch and its centre would fall
// outside it. A bifurcate stem is a component of the fork classes, by default 5. Components
// smaller than the minimum areas are noise of the segmenter and are dropped (counted).
#pragma once

#include <cstdint>

#include "algorithms/core/labels.hpp"
#include "algorithms/morphology/connected_components.hpp"
#include "algorithms/segmentation/instances.hpp"

namespace pickline::segmentation {

struct LabelInstancesParams {
    morphology::LabelSet bunchLabels =
        morphology::LabelSet::of({kLabelBunch, kLabelStemBifurcation});
    morphology::LabelSet forkLabels = morphology::LabelSet::of({kLabelStemBifurcation});
    std::uint32_t maxBunches = 32;
    std::uint32_t maxForks = 64;
    // Pipeline choices (the paper's Mask R-CNN has its own score threshold): at about 100 mm a
    // bunch is tens of thousands of pixels and a bifurcate stem hundreds; smaller pieces are label
    // noise.
    std::uint32_t minBunchArea = 200;
    std::uint32_t minForkArea = 20;
};

class LabelInstances final : public InstanceSource {
public:
    explicit LabelInstances(const LabelInstancesParams& params = {}) noexcept : params_(params) {}

    const char* description() const noexcept override {
        return "label map: 8-connected components";
    }
    Status configure(int colourWidth, int colourHeight, Arena& arena) noexcept override;
    // `labels` must be the configured size; `colour` is not read.
    Expected<Instances> process(ConstColourView colour, ConstLabelView labels) noexcept override;

private:
    static std::uint32_t fill(const morphology::ConnectedComponents& cc,
                              std::span<InstanceMask> out) noexcept;

    LabelInstancesParams params_;
    int width_ = 0, height_ = 0;
    morphology::ConnectedComponents bunchComponents_;
    morphology::ConnectedComponents forkComponents_;
    std::span<InstanceMask> bunches_;
    std::span<InstanceMask> forks_;
};

}  // namespace pickline::segmentation
