#include "algorithms/pipelines/stem_close/main_fork.hpp"

#include <cmath>

namespace pickline::pipelines {

int centreBunch(std::span<const segmentation::InstanceMask> bunches, float cx_px, float cy_px,
                CentreRule rule) noexcept {
    int best = -1;
    double bestDistance = 0.0;
    for (std::size_t i = 0; i < bunches.size(); ++i) {
        const segmentation::InstanceMask& b = bunches[i];
        const double dx = static_cast<double>(b.centreX_px) - static_cast<double>(cx_px);
        const double dy = static_cast<double>(b.centreY_px) - static_cast<double>(cy_px);
        const double d = rule == CentreRule::kCentreLine ? dx * dx : dx * dx + dy * dy;
        const bool better =
            best < 0 || d < bestDistance ||
            (d == bestDistance && b.area > bunches[static_cast<std::size_t>(best)].area);
        if (better) {
            best = static_cast<int>(i);
            bestDistance = d;
        }
    }
    return best;
}

ForkChoice mainFork(const segmentation::InstanceMask& bunch,
                    std::span<const segmentation::InstanceMask> forks) noexcept {
    ForkChoice choice;
    for (std::size_t i = 0; i < forks.size(); ++i) {
        const segmentation::InstanceMask& f = forks[i];
        const int x = static_cast<int>(std::lround(f.centreX_px));
        const int y = static_cast<int>(std::lround(f.centreY_px));
        if (!bunch.contains(x, y)) continue;
        ++choice.inside;
        if (choice.fork < 0 ||
            f.centreY_px < forks[static_cast<std::size_t>(choice.fork)].centreY_px) {
            choice.fork = static_cast<int>(i);
        }
    }
    return choice;
}

}  // namespace pickline::pipelines
