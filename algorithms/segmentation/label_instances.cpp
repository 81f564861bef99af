#include "algorithms/segmentation/label_instances.hpp"

namespace pickline::segmentation {

Status LabelInstances::configure(int colourWidth, int colourHeight, Arena& arena) noexcept {
    PICKLINE_TRY(bunchComponents_.configure({params_.maxBunches, params_.minBunchArea}, colourWidth,
                                            colourHeight, arena));
    PICKLINE_TRY(forkComponents_.configure({params_.maxForks, params_.minForkArea}, colourWidth,
                                           colourHeight, arena));
    auto bunches = arena.allocate<InstanceMask>(params_.maxBunches, "label_instances.bunches");
    if (!bunches) return std::unexpected(bunches.error());
    auto forks = arena.allocate<InstanceMask>(params_.maxForks, "label_instances.forks");
    if (!forks) return std::unexpected(forks.error());
    bunches_ = *bunches;
    forks_ = *forks;
    width_ = colourWidth;
    height_ = colourHeight;
    return {};
}

std::uint32_t LabelInstances::fill(const morphology::ConnectedComponents& cc,
                                   std::span<InstanceMask> out) noexcept {
    const ImageView<const std::uint16_t> labels = cc.labels();
    const auto comps = cc.components();
    for (std::size_t k = 0; k < comps.size(); ++k) {
        const morphology::Component& c = comps[k];
        InstanceMask& m = out[k];
        m.x0 = c.x0;
        m.y0 = c.y0;
        m.mask = ImageView<const std::uint16_t>::unchecked(&labels.at(c.x0, c.y0), c.x1 - c.x0 + 1,
                                                           c.y1 - c.y0 + 1, labels.strideBytes());
        m.value = static_cast<std::uint16_t>(k + 1);
        m.area = c.area;
        m.centreX_px = static_cast<float>(c.centreX());
        m.centreY_px = static_cast<float>(c.centreY());
        m.score = 1.0f;
    }
    return static_cast<std::uint32_t>(comps.size());
}

Expected<Instances> LabelInstances::process(ConstColourView, ConstLabelView labels) noexcept {
    if (bunches_.empty())
        return PICKLINE_FAIL(ErrorCode::kInternal, "label instances: process before configure");
    if (labels.empty()) {
        return PICKLINE_FAIL(
            ErrorCode::kInvalidArgument,
            "label instances need a label map with the bunch and bifurcate-stem classes "
            "(a segmenter, or --segmenter truth on a close-view replay)");
    }
    PICKLINE_TRY(checkSize(labels, width_, height_, "label map"));
    auto b = bunchComponents_.process(labels, params_.bunchLabels);
    if (!b) return std::unexpected(b.error());
    auto f = forkComponents_.process(labels, params_.forkLabels);
    if (!f) return std::unexpected(f.error());
    Instances out;
    const std::uint32_t nb = fill(bunchComponents_, bunches_);
    const std::uint32_t nf = fill(forkComponents_, forks_);
    out.bunches = {bunches_.data(), nb};
    out.forks = {forks_.data(), nf};
    out.dropped = b->droppedSmall + b->droppedOverflow + f->droppedSmall + f->droppedOverflow;
    return out;
}

}  // namespace pickline::segmentation
