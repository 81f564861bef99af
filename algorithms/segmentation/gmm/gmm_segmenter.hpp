// The citrus paper's Bayes-classifier segmentation (Sec. 2.2.2): a pixel is fruit when its
// posterior p(y1 | C) (eq. 3, from the two colour GMMs of gmm_model.hpp) is at least the
// threshold (0.2 in the paper), else background. Twig is never produced: the paper's classifier
// has two classes, so a pipeline that needs twigs cannot use this segmenter.
//
// Per pixel it costs one table read: configure() evaluates eq. 3 once per quantised colour, at the
// centre of each bin of 2^(8 - lutBits) levels per channel, into a 2^(3 lutBits)-byte table carved
// from the arena (6 bits: 64^3 = 256 KiB). lutBits = 8 is the exact classifier (16 MiB, slower to
// build); the error the quantisation adds is measured by tools/gmm/train_gmm.py on held-out pixels
// (see models/gmm/README.md).
#pragma once

#include <array>
#include <cstdint>
#include <span>

#include "algorithms/segmentation/gmm/gmm_model.hpp"
#include "algorithms/segmentation/segmenter.hpp"

namespace pickline::segmentation {

struct GmmSegmenterParams {
    double posteriorThreshold = 0.2;  // citrus paper Sec. 2.2.2: 0.2
    int lutBits = 6;                  // bits per channel of the table, 4..8
};

class GmmSegmenter final : public Segmenter {
public:
    // Fails on a threshold outside (0, 1) or lutBits outside 4..8.
    static Expected<GmmSegmenter> create(const GmmModel& model, const GmmSegmenterParams& params) noexcept;

    const char* description() const noexcept override { return description_.data(); }
    // Carves the table and, on a real arena, fills it (about 2.6 M component evaluations at 6 bits).
    Status configure(int colourWidth, int colourHeight, Arena& arena) override;
    Status segment(ConstColourView colour, LabelView labels) noexcept override;

    // The label of one colour through the table (after configure on a real arena).
    std::uint8_t classify(Rgb8 c) const noexcept { return lut_[index(c)]; }
    // The same decision without the table: eq. 3 at the exact colour.
    std::uint8_t classifyExact(Rgb8 c) const noexcept;
    const GmmModel& model() const noexcept { return model_; }
    int lutBits() const noexcept { return bits_; }

private:
    GmmSegmenter(const GmmModel& model, const GmmSegmenterParams& params) noexcept;
    std::uint32_t index(Rgb8 c) const noexcept {
        const unsigned s = static_cast<unsigned>(8 - bits_);
        return (static_cast<std::uint32_t>(c.r >> s) << (2 * bits_)) |
               (static_cast<std::uint32_t>(c.g >> s) << bits_) | static_cast<std::uint32_t>(c.b >> s);
    }
    void fillTable() noexcept;

    GmmModel model_;
    double threshold_ = 0.2;
    int bits_ = 6;
    int width_ = 0;
    int height_ = 0;
    std::span<std::uint8_t> lut_;
    std::array<char, 64> description_{};
};

}  // namespace pickline::segmentation
