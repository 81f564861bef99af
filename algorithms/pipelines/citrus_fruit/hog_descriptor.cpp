#include "algorithms/pipelines/citrus_fruit/hog_descriptor.hpp"

#include <algorithm>
#include <cmath>

namespace pickline::pipelines {

namespace {

constexpr int kCellsPerSide = HogDescriptor::kBlock / HogDescriptor::kCell;  // 2 per block side
constexpr double kPi = 3.14159265358979323846;

// Reflect-101 neighbour inside [0, n).
int mirror(int i, int n) noexcept { return i < 0 ? -i : (i >= n ? 2 * n - 2 - i : i); }

// Tent weight of block pixel coordinate p into cell c along one axis (OpenCV's bilinear weights
// between cell centres, unclamped at the block border).
float tent(int p, int c) noexcept {
    const float pos = (static_cast<float>(p) + 0.5f) / static_cast<float>(HogDescriptor::kCell) - 0.5f;
    return std::max(0.0f, 1.0f - std::fabs(pos - static_cast<float>(c)));
}

struct Vote {
    float g0, g1;        // magnitude into bins h0 and h1
    std::uint8_t h0, h1;
};

}  // namespace

HogDescriptor::HogDescriptor() noexcept {
    const float sigma = static_cast<float>(kBlock + kBlock) / 8.0f;  // OpenCV's default window sigma
    const float scale = 1.0f / (sigma * sigma * 2.0f);
    const float half = static_cast<float>(kBlock) * 0.5f;
    for (int i = 0; i < kBlock; ++i) {
        for (int j = 0; j < kBlock; ++j) {
            const float di = static_cast<float>(i) - half;
            const float dj = static_cast<float>(j) - half;
            const float gauss = std::exp(-(di * di + dj * dj) * scale);
            auto& w = weights_[static_cast<std::size_t>(i * kBlock + j)];
            for (int cx = 0; cx < kCellsPerSide; ++cx) {
                for (int cy = 0; cy < kCellsPerSide; ++cy) {
                    w[static_cast<std::size_t>(cx * kCellsPerSide + cy)] = gauss * (tent(j, cx) * tent(i, cy));
                }
            }
        }
    }
}

void HogDescriptor::compute(const Rgb8* patch, int stride, std::span<float, kSize> out) const noexcept {
    // Gradient votes per pixel of the window.
    Vote votes[kWindow * kWindow];
    const float angleScale = static_cast<float>(kBins / kPi);
    for (int y = 0; y < kWindow; ++y) {
        const Rgb8* row = patch + static_cast<std::ptrdiff_t>(y) * stride;
        const Rgb8* up = patch + static_cast<std::ptrdiff_t>(mirror(y - 1, kWindow)) * stride;
        const Rgb8* down = patch + static_cast<std::ptrdiff_t>(mirror(y + 1, kWindow)) * stride;
        for (int x = 0; x < kWindow; ++x) {
            const Rgb8& l = row[mirror(x - 1, kWindow)];
            const Rgb8& r = row[mirror(x + 1, kWindow)];
            // The channel of largest magnitude; ties go to the lower channel index, as OpenCV's
            // vector path (SSE2 and NEON) decides.
            const float dx2 = static_cast<float>(r.b) - static_cast<float>(l.b);
            const float dy2 = static_cast<float>(down[x].b) - static_cast<float>(up[x].b);
            const float dx1 = static_cast<float>(r.g) - static_cast<float>(l.g);
            const float dy1 = static_cast<float>(down[x].g) - static_cast<float>(up[x].g);
            const float dx0 = static_cast<float>(r.r) - static_cast<float>(l.r);
            const float dy0 = static_cast<float>(down[x].r) - static_cast<float>(up[x].r);
            const float m2 = dx2 * dx2 + dy2 * dy2;
            const float m1 = dx1 * dx1 + dy1 * dy1;
            const float m0 = dx0 * dx0 + dy0 * dy0;
            float dx = m2 > m1 ? dx2 : dx1;
            float dy = m2 > m1 ? dy2 : dy1;
            float best = std::max(m2, m1);
            if (!(best > m0)) {
                dx = dx0;
                dy = dy0;
                best = m0;
            }
            const float mag = std::sqrt(best);
            double theta = std::atan2(static_cast<double>(dy), static_cast<double>(dx));
            if (theta < 0.0) theta += 2.0 * kPi;
            float a = static_cast<float>(theta) * angleScale - 0.5f;
            int h = static_cast<int>(std::floor(a));
            a -= static_cast<float>(h);
            if (h < 0) {
                h += kBins;
            } else if (h >= kBins) {
                h -= kBins;
            }
            Vote& v = votes[y * kWindow + x];
            v.g0 = mag * (1.0f - a);
            v.g1 = mag * a;
            v.h0 = static_cast<std::uint8_t>(h);
            v.h1 = static_cast<std::uint8_t>(h + 1 < kBins ? h + 1 : 0);
        }
    }
    // Blocks column by column; inside a block the cells column by column.
    for (int bx = 0; bx < kBlocksPerSide; ++bx) {
        for (int by = 0; by < kBlocksPerSide; ++by) {
            float* hist = out.data() + (bx * kBlocksPerSide + by) * kBlockValues;
            std::fill(hist, hist + kBlockValues, 0.0f);
            for (int i = 0; i < kBlock; ++i) {
                for (int j = 0; j < kBlock; ++j) {
                    const Vote& v = votes[(by * kStride + i) * kWindow + bx * kStride + j];
                    const auto& w = weights_[static_cast<std::size_t>(i * kBlock + j)];
                    for (int c = 0; c < kCellsPerBlock; ++c) {
                        const float wc = w[static_cast<std::size_t>(c)];
                        if (wc == 0.0f) continue;
                        hist[c * kBins + v.h0] += v.g0 * wc;
                        hist[c * kBins + v.h1] += v.g1 * wc;
                    }
                }
            }
            // L2-Hys.
            float sum = 0.0f;
            for (int k = 0; k < kBlockValues; ++k) sum += hist[k] * hist[k];
            const float scale = 1.0f / (std::sqrt(sum) + static_cast<float>(kBlockValues) * 0.1f);
            sum = 0.0f;
            for (int k = 0; k < kBlockValues; ++k) {
                hist[k] = std::min(hist[k] * scale, 0.2f);
                sum += hist[k] * hist[k];
            }
            const float scale2 = 1.0f / (std::sqrt(sum) + 1e-3f);
            for (int k = 0; k < kBlockValues; ++k) hist[k] *= scale2;
        }
    }
}

}  // namespace pickline::pipelines
