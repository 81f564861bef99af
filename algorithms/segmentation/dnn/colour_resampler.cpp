#include "algorithms/segmentation/dnn/colour_resampler.hpp"

#include <algorithm>
#include <cmath>


namespace pickline::segmentation {

int ResampleAxis::tapsFor(ResizeKind kind, int source, int target) noexcept {
    switch (kind) {
        case ResizeKind::kNearest: return 1;
        case ResizeKind::kLinear: return 2;
        case ResizeKind::kArea: {
            // A box of N/n source pixels starting anywhere covers at most ceil(N/n) + 1 of them.
            const int whole = (source + target - 1) / target;
            return whole + 1;
        }
    }
    return 1;
}

Status ResampleAxis::configure(ResizeKind kind, int source, int target, Arena& arena, const char* name) noexcept {
    if (source <= 0 || target <= 0) {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument, "%s: %d -> %d samples", name, source, target);
    }
    taps = tapsFor(kind, source, target);
    auto f = arena.allocate<std::int32_t>(static_cast<std::size_t>(target), name);
    if (!f) return std::unexpected(f.error());
    auto w = arena.allocate<float>(static_cast<std::size_t>(target) * static_cast<std::size_t>(taps), name);
    if (!w) return std::unexpected(w.error());
    first = *f;
    weight = *w;
    if (arena.isSizing()) return {};
    const double scale = static_cast<double>(source) / static_cast<double>(target);
    const auto tapIndex = [&](int o, int t) { return static_cast<std::size_t>(o) * static_cast<std::size_t>(taps) +
                                                     static_cast<std::size_t>(t); };
    for (int o = 0; o < target; ++o) {
        switch (kind) {
            case ResizeKind::kNearest: {
                const long long s = static_cast<long long>(o) * source / target;
                first[static_cast<std::size_t>(o)] = static_cast<std::int32_t>(s);
                weight[tapIndex(o, 0)] = 1.0f;
                break;
            }
            case ResizeKind::kLinear: {
                double f0 = (o + 0.5) * scale - 0.5;
                f0 = std::max(f0, 0.0);
                int i0 = static_cast<int>(std::floor(f0));
                double a = f0 - i0;
                if (i0 >= source - 1) {
                    i0 = source - 1;
                    a = 0.0;
                }
                first[static_cast<std::size_t>(o)] = i0;
                weight[tapIndex(o, 0)] = static_cast<float>(1.0 - a);
                weight[tapIndex(o, 1)] = static_cast<float>(a);
                break;
            }
            case ResizeKind::kArea: {
                const double lo = o * scale;
                const double hi = (o + 1) * scale;
                const int i0 = static_cast<int>(std::floor(lo));
                first[static_cast<std::size_t>(o)] = i0;
                for (int t = 0; t < taps; ++t) {
                    const double a = std::max(lo, static_cast<double>(i0 + t));
                    const double b = std::min(hi, static_cast<double>(i0 + t + 1));
                    const bool inside = i0 + t < source && b > a;
                    weight[tapIndex(o, t)] = inside ? static_cast<float>((b - a) / scale) : 0.0f;
                }
                break;
            }
        }
    }
    return {};
}

Status ColourResampler::configure(ResizeKind kind, int sourceWidth, int sourceHeight, int targetWidth,
                                  int targetHeight, Arena& arena) noexcept {
    sourceWidth_ = sourceWidth;
    sourceHeight_ = sourceHeight;
    targetWidth_ = targetWidth;
    targetHeight_ = targetHeight;
    PICKLINE_TRY(x_.configure(kind, sourceWidth, targetWidth, arena, "dnn.resize_columns"));
    PICKLINE_TRY(y_.configure(kind, sourceHeight, targetHeight, arena, "dnn.resize_rows"));
    auto row = arena.allocate<float>(static_cast<std::size_t>(targetWidth) * 3, "dnn.resize_row");
    if (!row) return std::unexpected(row.error());
    row_ = *row;
    return {};
}

Status ColourResampler::run(ConstColourView source, std::span<Rgb8> target) noexcept {
    if (source.width() != sourceWidth_ || source.height() != sourceHeight_ || source.empty()) {
        return PICKLINE_FAIL(ErrorCode::kFormat, "dnn: colour frame %dx%d, configured for %dx%d", source.width(),
                             source.height(), sourceWidth_, sourceHeight_);
    }
    if (target.size() != static_cast<std::size_t>(targetWidth_) * static_cast<std::size_t>(targetHeight_)) {
        return PICKLINE_FAIL(ErrorCode::kInternal, "dnn: resize target of %zu pixels, configured %dx%d",
                             target.size(), targetWidth_, targetHeight_);
    }
    const int tx = x_.taps;
    const int ty = y_.taps;
    const int lastX = sourceWidth_ - 1;
    const int lastY = sourceHeight_ - 1;
    float* acc = row_.data();
    for (int y = 0; y < targetHeight_; ++y) {
        std::fill(row_.begin(), row_.end(), 0.0f);
        const std::size_t wy0 = static_cast<std::size_t>(y) * static_cast<std::size_t>(ty);
        for (int j = 0; j < ty; ++j) {
            const float wy = y_.weight[wy0 + static_cast<std::size_t>(j)];
            if (wy == 0.0f) continue;
            const Rgb8* in = source.row(std::min(y_.first[static_cast<std::size_t>(y)] + j, lastY));
            for (int x = 0; x < targetWidth_; ++x) {
                const std::size_t wx0 = static_cast<std::size_t>(x) * static_cast<std::size_t>(tx);
                const int x0 = x_.first[static_cast<std::size_t>(x)];
                float r = 0.0f, g = 0.0f, b = 0.0f;
                for (int i = 0; i < tx; ++i) {
                    const float wx = x_.weight[wx0 + static_cast<std::size_t>(i)];
                    const Rgb8 p = in[std::min(x0 + i, lastX)];
                    r += wx * static_cast<float>(p.r);
                    g += wx * static_cast<float>(p.g);
                    b += wx * static_cast<float>(p.b);
                }
                float* a = acc + 3 * x;
                a[0] += wy * r;
                a[1] += wy * g;
                a[2] += wy * b;
            }
        }
        Rgb8* out = target.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(targetWidth_);
        const auto level = [](float v) {
            return static_cast<std::uint8_t>(std::clamp(static_cast<int>(v + 0.5f), 0, 255));
        };
        for (int x = 0; x < targetWidth_; ++x) {
            out[x] = Rgb8{level(acc[3 * x]), level(acc[3 * x + 1]), level(acc[3 * x + 2])};
        }
    }
    return {};
}

}  // namespace pickline::segmentation
