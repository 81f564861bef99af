#include "algorithms/pipelines/stem_close/stem_close_pipeline.hpp"

#include <algorithm>
#include <cmath>

#include "algorithms/detection/box_centres.hpp"

namespace pickline::pipelines {

namespace {

// The grid step (in both directions) at which a box of `cells` cells gives at most `capacity`
// samples.
int sampleStep(std::size_t cells, std::size_t capacity) noexcept {
    int step = 1;
    while (cells / (static_cast<std::size_t>(step) * static_cast<std::size_t>(step)) > capacity) ++step;
    return step;
}

}  // namespace

const char* stemCloseFailure(std::uint16_t flags) noexcept {
    if (flags & kStemCloseNoBunch) return "no bunch";
    if (flags & kStemCloseNoFork) return "no bifurcate stem inside the bunch";
    if (flags & kStemCloseEmptyStem) return "empty fruit-bearing stem mask";
    if (flags & kStemCloseNoDepth) return "no depth on the main bifurcate stem";
    if (flags & kStemCloseTooLarge) return "stem larger than the configured stem box";
    if (flags & kStemCloseNoLine) return "no line from the stem's skeleton";
    return "";
}

Status StemClosePipeline::configure(const StemCloseParams& params, const CameraModel& depthCamera,
                                    const CameraModel& colourCamera,
                                    const RigidTransform& colourFromDepth, Arena& arena) noexcept {
    if (!(params.referenceWindow > 0.0f && params.referenceWindow <= 1.0f)) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange,
                             "stem close: referenceWindow %g must be in (0, 1]",
                             static_cast<double>(params.referenceWindow));
    }
    if (params.minDepthSamples < 1 || params.maxWindowCells < params.minDepthSamples) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange,
                             "stem close: minDepthSamples %u must be 1..maxWindowCells (%u)",
                             params.minDepthSamples, params.maxWindowCells);
    }
    if (!(params.referenceBand_mm > 0.0f) ||
        !(params.referenceFrontShare >= 0.0f && params.referenceFrontShare <= 1.0f)) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange,
                             "stem close: referenceBand_mm %g must be positive and "
                             "referenceFrontShare %g in [0, 1]",
                             static_cast<double>(params.referenceBand_mm),
                             static_cast<double>(params.referenceFrontShare));
    }
    if (!(params.maxLean > 0.0f) || !(params.minTiltSpan_mm >= 0.0f)) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange,
                             "stem close: maxLean %g must be positive, minTiltSpan_mm %g not "
                             "negative",
                             static_cast<double>(params.maxLean),
                             static_cast<double>(params.minTiltSpan_mm));
    }
    PICKLINE_TRY(colourCamera.validate("stem close: colour camera"));
    registration::RegistrationParams reg = params.registration;
    reg.gatherLabels = false;  // depth only: the instances carry the classes
    PICKLINE_TRY(registration_.configure(reg, depthCamera, colourCamera, colourFromDepth, arena));
    PICKLINE_TRY(grid_.configure(params.grid, depthCamera, colourCamera, colourFromDepth, arena));
    const int w = colourCamera.intrinsics.width;
    const int h = colourCamera.intrinsics.height;
    PICKLINE_TRY(stemMask_.configure(params.stemMask, w, h, arena));
    if (params.maxStemWidth_px < 1 || params.maxStemHeight_px < 1) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange, "stem close: stem box %dx%d must be positive",
                             params.maxStemWidth_px, params.maxStemHeight_px);
    }
    PICKLINE_TRY(line_.configure(params.line, std::min(w, params.maxStemWidth_px),
                                 std::min(h, params.maxStemHeight_px), arena));
    auto window = arena.allocate<float>(params.maxWindowCells, "stem_close.reference_window");
    if (!window) return std::unexpected(window.error());
    window_ = *window;
    params_ = params;
    colour_ = colourCamera;
    depthFromColour_ = colourFromDepth.inverse();
    return {};
}

float StemClosePipeline::referenceDepth(const segmentation::InstanceMask& fork,
                                        std::uint32_t& samples) noexcept {
    samples = 0;
    const int s = grid_.scale();
    const float halfW = 0.5f * params_.referenceWindow * static_cast<float>(fork.mask.width());
    const float halfH = 0.5f * params_.referenceWindow * static_cast<float>(fork.mask.height());
    const float fs = static_cast<float>(s);
    // Cells whose colour pixels [g s, (g + 1) s) meet the window; at least the centre's cell.
    const int gx0 =
        std::max(0, static_cast<int>(std::floor((fork.centreX_px + 0.5f - halfW) / fs)));
    const int gy0 =
        std::max(0, static_cast<int>(std::floor((fork.centreY_px + 0.5f - halfH) / fs)));
    const int gx1 = std::min(
        grid_.width() - 1,
        std::max(gx0, static_cast<int>(std::ceil((fork.centreX_px + 0.5f + halfW) / fs)) - 1));
    const int gy1 = std::min(
        grid_.height() - 1,
        std::max(gy0, static_cast<int>(std::ceil((fork.centreY_px + 0.5f + halfH) / fs)) - 1));
    if (gx1 < gx0 || gy1 < gy0) return 0.0f;
    const std::size_t cells =
        static_cast<std::size_t>(gx1 - gx0 + 1) * static_cast<std::size_t>(gy1 - gy0 + 1);
    const int step = sampleStep(cells, window_.size());
    std::size_t n = 0;
    const auto gw = static_cast<std::uint32_t>(grid_.width());
    for (int gy = gy0; gy <= gy1; gy += step) {
        for (int gx = gx0; gx <= gx1 && n < window_.size(); gx += step) {
            // A cell counts when the colour pixel at its middle is on the fork.
            if (!fork.contains(gx * s + s / 2, gy * s + s / 2)) continue;
            const std::uint32_t cell =
                static_cast<std::uint32_t>(gy) * gw + static_cast<std::uint32_t>(gx);
            if (grid_.sampleInCell(cell) == registration::ColourGridRegistration::kNoSample)
                continue;
            window_[n++] = grid_.sampleZInCell(cell);
        }
    }
    samples = static_cast<std::uint32_t>(n);
    if (n < params_.minDepthSamples) return 0.0f;
    // The front surface: the first depth with enough samples within the band behind it.
    std::sort(window_.begin(), window_.begin() + static_cast<std::ptrdiff_t>(n));
    const auto share = static_cast<std::size_t>(
        std::ceil(static_cast<double>(params_.referenceFrontShare) * static_cast<double>(n)));
    const std::size_t k = std::max<std::size_t>({params_.minDepthSamples, share, 1});
    std::size_t front = 0;
    for (std::size_t i = 0; i + k <= n; ++i) {
        if (window_[i + k - 1] - window_[i] <= params_.referenceBand_mm) {
            front = i;
            break;
        }
    }
    std::size_t end = front;
    while (end < n && window_[end] - window_[front] <= params_.referenceBand_mm) ++end;
    const std::size_t m = end - front;
    samples = static_cast<std::uint32_t>(m);
    if (m < params_.minDepthSamples) return 0.0f;
    // Sorted: the median of the front samples directly.
    const float* f = window_.data() + front;
    return m % 2 == 1 ? f[m / 2] : 0.5f * (f[m / 2 - 1] + f[m / 2]);
}

float StemClosePipeline::stemLean(float forkRow, float z_mm, std::uint32_t& samples) noexcept {
    samples = 0;
    const ConstLabelView stem = stemMask_.mask();
    const int sx0 = stemMask_.x0();
    const int sy0 = stemMask_.y0();
    const int s = grid_.scale();
    // Millimetres of height per colour row at the reference depth.
    const double mmPerRow = static_cast<double>(z_mm) / colour_.intrinsics.fy;
    const int gx0 = std::max(0, sx0 / s);
    const int gy0 = std::max(0, sy0 / s);
    const int gx1 = std::min(grid_.width() - 1, (sx0 + stem.width() - 1) / s);
    const int gy1 = std::min(grid_.height() - 1, (sy0 + stem.height() - 1) / s);
    const std::size_t cells = gx1 < gx0 || gy1 < gy0
                                  ? 0
                                  : static_cast<std::size_t>(gx1 - gx0 + 1) *
                                        static_cast<std::size_t>(gy1 - gy0 + 1);
    const int step = sampleStep(cells, window_.size());
    std::size_t n = 0;
    const auto gw = static_cast<std::uint32_t>(grid_.width());
    for (int gy = gy0; gy <= gy1; gy += step) {
        const int v = gy * s + s / 2;
        const double height_mm = (static_cast<double>(forkRow) - v) * mmPerRow;
        if (std::abs(height_mm) < static_cast<double>(params_.minTiltSpan_mm)) continue;
        const int my = v - sy0;
        if (my < 0 || my >= stem.height()) continue;
        for (int gx = gx0; gx <= gx1 && n < window_.size(); gx += step) {
            const int mx = gx * s + s / 2 - sx0;
            if (mx < 0 || mx >= stem.width() || stem.at(mx, my) == 0) continue;
            const std::uint32_t cell =
                static_cast<std::uint32_t>(gy) * gw + static_cast<std::uint32_t>(gx);
            if (grid_.sampleInCell(cell) == registration::ColourGridRegistration::kNoSample)
                continue;
            const double lean =
                (static_cast<double>(grid_.sampleZInCell(cell)) - static_cast<double>(z_mm)) /
                height_mm;
            if (std::abs(lean) > static_cast<double>(params_.maxLean)) continue;
            window_[n++] = static_cast<float>(lean);
        }
    }
    samples = static_cast<std::uint32_t>(n);
    if (n < params_.minDepthSamples) return 0.0f;
    return detection::medianOf(window_.data(), n);
}

Expected<StemCloseResult> StemClosePipeline::process(ConstDepthView depth,
                                                     const segmentation::Instances& instances,
                                                     const StageHooks& hooks) noexcept {
    if (window_.empty())
        return PICKLINE_FAIL(ErrorCode::kInternal, "stem close: process before configure");
    StemCloseResult r;
    r.bunches = static_cast<std::uint32_t>(instances.bunches.size());
    r.forks = static_cast<std::uint32_t>(instances.forks.size());
    if (instances.dropped > 0) r.flags |= kStemCloseDropped;
    {
        HookedStage stage(hooks, "selection");
        const float cx = 0.5f * static_cast<float>(colour_.intrinsics.width - 1);
        const float cy = 0.5f * static_cast<float>(colour_.intrinsics.height - 1);
        r.bunch = centreBunch(instances.bunches, cx, cy, params_.centreRule);
        if (r.bunch < 0) {
            r.flags |= kStemCloseNoBunch;
            return r;
        }
        const ForkChoice f =
            mainFork(instances.bunches[static_cast<std::size_t>(r.bunch)], instances.forks);
        r.fork = f.fork;
        r.forksInside = f.inside;
        if (r.fork < 0) {
            r.flags |= kStemCloseNoFork;
            return r;
        }
    }
    const segmentation::InstanceMask& bunch = instances.bunches[static_cast<std::size_t>(r.bunch)];
    const segmentation::InstanceMask& fork = instances.forks[static_cast<std::size_t>(r.fork)];
    {
        HookedStage stage(hooks, "stem_mask");
        auto m = stemMask_.process(bunch, fork);
        if (!m) return std::unexpected(m.error());
        r.stemMask = *m;
        if (m->empty) r.flags |= kStemCloseEmptyStem;
        if (m->pieces > 1) r.flags |= kStemCloseBroken;
    }
    {
        HookedStage stage(hooks, "registration");
        auto reg = registration_.process(depth, ConstLabelView{});
        if (!reg) return std::unexpected(reg.error());
        r.registration = *reg;
        auto g = grid_.processDepth(registration_.xyz(), registration_.colourPixels(),
                                    registration_.colourZ());
        if (!g) return std::unexpected(g.error());
    }
    {
        HookedStage stage(hooks, "reference");
        r.reference_px = {fork.centreX_px, fork.centreY_px};
        r.referenceZ_mm = referenceDepth(fork, r.depthSamples);
        if (!(r.referenceZ_mm > 0.0f)) {
            r.flags |= kStemCloseNoDepth;
        } else {
            const Eigen::Vector3d c =
                colour_.backproject(fork.centreX_px, fork.centreY_px, r.referenceZ_mm);
            r.reference_mm = depthFromColour_.apply(c).cast<float>();
            if (params_.stemTilt && !r.stemMask.empty) {
                r.lean = stemLean(fork.centreY_px, r.referenceZ_mm, r.leanSamples);
                if (r.leanSamples < params_.minDepthSamples) r.lean = 0.0f;
            }
        }
    }
    if (!r.found()) return r;
    {
        HookedStage stage(hooks, "line");
        PickingLine line;
        // z rises by lean per unit of height, and height grows as the row falls.
        const float zPerRow = -r.lean * r.referenceZ_mm / static_cast<float>(colour_.intrinsics.fy);
        auto l = line_.process(stemMask_.mask(), stemMask_.x0(), stemMask_.y0(), colour_,
                               r.referenceZ_mm, zPerRow, fork.centreY_px, line, r.image);
        if (!l) return std::unexpected(l.error());
        r.lineStats = *l;
        if (l->tooLarge) {
            r.flags |= kStemCloseTooLarge;
            return r;
        }
        if (!l->fitted) {
            r.flags |= kStemCloseNoLine;
            return r;
        }
        r.line = line;
        r.line.p0_mm = depthFromColour_.apply(line.p0_mm.cast<double>()).cast<float>();
        r.line.p1_mm = depthFromColour_.apply(line.p1_mm.cast<double>()).cast<float>();
        r.line.pickingPoint_mm = r.line.p1_mm;  // the top end
        r.line.direction =
            depthFromColour_.rotate(line.direction.cast<double>()).normalized().cast<float>();
    }
    return r;
}

}  // namespace pickline::pipelines
