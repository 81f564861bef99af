#include "algorithms/morphology/fruitless_twig_filter.hpp"

#include <algorithm>
#include <cstring>

namespace pickline::morphology {

namespace {

// Some byte of p[0..8) equals the byte repeated in `pattern` (the zero-byte test of the XOR).
inline bool hasByte(const std::uint8_t* p, std::uint64_t pattern) noexcept {
    std::uint64_t v;
    std::memcpy(&v, p, sizeof v);
    v ^= pattern;
    return ((v - 0x0101010101010101ull) & ~v & 0x8080808080808080ull) != 0;
}

}  // namespace

Status FruitlessTwigFilter::configure(const FruitlessTwigParams& params, int maxWidth,
                                      int maxHeight, Arena& arena) noexcept {
    if (params.windowSize < 1 || params.windowSize % 2 == 0 || params.windowSize > 255) {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument,
                             "fruitless-twig: windowSize %d must be odd, 1..255", params.windowSize);
    }
    if (params.twigLabel == params.fruitLabel) {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument,
                             "fruitless-twig: twig and fruit labels are both %u", params.twigLabel);
    }
    if (maxWidth <= 0 || maxHeight <= 0 || maxWidth > 16384 || maxHeight > 16384) {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument,
                             "fruitless-twig: largest image %dx%d must be 1..16384 on each side",
                             maxWidth, maxHeight);
    }
    const std::size_t pixels =
        static_cast<std::size_t>(maxWidth) * static_cast<std::size_t>(maxHeight);
    // A new provisional label starts only at a pixel whose west, north-west, north and north-east
    // neighbours are not twig, so no two starts touch: at most one per 2x2 block.
    const std::size_t maxLabels = static_cast<std::size_t>((maxWidth + 1) / 2) *
                                      static_cast<std::size_t>((maxHeight + 1) / 2) + 1;
    auto rowHasFruit = arena.allocate<std::uint8_t>(pixels, "fruitless-twig.row-has-fruit");
    if (!rowHasFruit) return std::unexpected(rowHasFruit.error());
    auto rowFlags = arena.allocate<std::uint8_t>(static_cast<std::size_t>(maxWidth + params.windowSize),
                                                 "fruitless-twig.row-flags");
    if (!rowFlags) return std::unexpected(rowFlags.error());
    auto columnCount = arena.allocate<std::uint16_t>(static_cast<std::size_t>(maxWidth),
                                                     "fruitless-twig.column-count");
    if (!columnCount) return std::unexpected(columnCount.error());
    auto labels = arena.allocate<std::uint32_t>(pixels, "fruitless-twig.labels");
    if (!labels) return std::unexpected(labels.error());
    auto parent = arena.allocate<std::uint32_t>(maxLabels, "fruitless-twig.parent");
    if (!parent) return std::unexpected(parent.error());
    auto fruitful = arena.allocate<std::uint8_t>(maxLabels, "fruitless-twig.fruitful");
    if (!fruitful) return std::unexpected(fruitful.error());
    params_ = params;
    radius_ = params.windowSize / 2;
    rowHasFruit_ = *rowHasFruit;
    rowFlags_ = *rowFlags;
    columnCount_ = *columnCount;
    labels_ = *labels;
    parent_ = *parent;
    fruitful_ = *fruitful;
    maxWidth_ = maxWidth;
    maxHeight_ = maxHeight;
    return {};
}

void FruitlessTwigFilter::countFruitAlongRows(ConstLabelView labels) noexcept {
    // Per row: fruit flags 0/1 framed by radius_ zeros (the window clipped to the row), then the
    // OR of the window's 2 * radius_ + 1 shifts: byte operations the compiler vectorises.
    const std::uint8_t fruit = params_.fruitLabel;
    const auto r = static_cast<std::size_t>(radius_);
    const auto w = static_cast<std::size_t>(width_);
    std::uint8_t* flags = rowFlags_.data();
    std::fill_n(flags, r, std::uint8_t{0});
    std::fill_n(flags + r + w, r, std::uint8_t{0});
    for (int y = 0; y < height_; ++y) {
        const std::uint8_t* in = labels.row(y);
        std::uint8_t* out = rowHasFruit_.data() + static_cast<std::size_t>(y) * w;
        std::uint8_t any = 0;
        for (std::size_t x = 0; x < w; ++x) {
            const auto f = static_cast<std::uint8_t>(in[x] == fruit ? 1 : 0);
            flags[r + x] = f;
            any = static_cast<std::uint8_t>(any | f);
        }
        if (any == 0) {
            std::memset(out, 0, w);
            continue;
        }
        std::memcpy(out, flags, w);
        for (std::size_t k = 1; k <= 2 * r; ++k) {
            const std::uint8_t* shifted = flags + k;
            for (std::size_t x = 0; x < w; ++x) out[x] = static_cast<std::uint8_t>(out[x] | shifted[x]);
        }
    }
}

void FruitlessTwigFilter::slideColumnWindow(int y) noexcept {
    // Moves the window from rows [y - 1 - r, y - 1 + r] to [y - r, y + r].
    const auto w = static_cast<std::size_t>(width_);
    const int enter = y + radius_;
    const int leave = y - radius_ - 1;
    if (enter < height_) {
        const std::uint8_t* in = rowHasFruit_.data() + static_cast<std::size_t>(enter) * w;
        for (std::size_t x = 0; x < w; ++x) columnCount_[x] = static_cast<std::uint16_t>(columnCount_[x] + in[x]);
    }
    if (leave >= 0) {
        const std::uint8_t* out = rowHasFruit_.data() + static_cast<std::size_t>(leave) * w;
        for (std::size_t x = 0; x < w; ++x) columnCount_[x] = static_cast<std::uint16_t>(columnCount_[x] - out[x]);
    }
}

std::uint32_t FruitlessTwigFilter::find(std::uint32_t label) noexcept {
    std::uint32_t root = label;
    while (parent_[root] != root) root = parent_[root];
    while (parent_[label] != root) {  // path compression, iterative
        const std::uint32_t up = parent_[label];
        parent_[label] = root;
        label = up;
    }
    return root;
}

std::uint32_t FruitlessTwigFilter::unite(std::uint32_t a, std::uint32_t b) noexcept {
    const std::uint32_t ra = find(a);
    const std::uint32_t rb = find(b);
    // The smaller label becomes the root, so parent_[l] <= l always; resolve() relies on it.
    if (ra < rb) {
        parent_[rb] = ra;
        return ra;
    }
    parent_[ra] = rb;
    return rb;
}

void FruitlessTwigFilter::labelRow(ConstLabelView labels, int y) noexcept {
    const std::uint8_t twig = params_.twigLabel;
    const auto w = static_cast<std::size_t>(width_);
    const std::uint8_t* in = labels.row(y);
    std::uint32_t* row = labels_.data() + static_cast<std::size_t>(y) * w;
    const std::uint32_t* above = y > 0 ? row - w : nullptr;
    const std::uint64_t twigBytes = 0x0101010101010101ull * twig;
    for (int x = 0; x < width_; ++x) {
        if (x + 8 <= width_ && !hasByte(in + x, twigBytes)) {  // no twig in the next eight
            std::fill_n(row + x, 8, 0u);
            x += 7;
            continue;
        }
        if (in[x] != twig) {
            row[x] = 0;
            continue;
        }
        // Already labelled 8-neighbours: west, north-west, north, north-east.
        std::uint32_t label = x > 0 ? row[x - 1] : 0;
        if (above != nullptr) {
            const std::uint32_t seen[3] = {x > 0 ? above[x - 1] : 0u, above[x],
                                           x + 1 < width_ ? above[x + 1] : 0u};
            for (const std::uint32_t s : seen) {
                if (s == 0) continue;
                label = label == 0 ? s : unite(label, s);
            }
        }
        if (label == 0) {
            label = ++labelCount_;
            parent_[label] = label;
            fruitful_[label] = 0;
        }
        row[x] = label;
        if (columnCount_[static_cast<std::size_t>(x)] > 0) fruitful_[label] = 1;
    }
}

void FruitlessTwigFilter::resolve() noexcept {
    // Ascending order: parent_[l] < l is final by the time l is reached.
    for (std::uint32_t l = 1; l <= labelCount_; ++l) {
        parent_[l] = parent_[parent_[l]];
        if (parent_[l] != l) {
            fruitful_[parent_[l]] = static_cast<std::uint8_t>(fruitful_[parent_[l]] | fruitful_[l]);
        } else {
            ++stats_.regions;
        }
    }
    for (std::uint32_t l = 1; l <= labelCount_; ++l) {
        if (parent_[l] == l && fruitful_[l] != 0) ++stats_.regionsKept;
    }
}

Status FruitlessTwigFilter::process(ConstLabelView labels, LabelView twigMask) noexcept {
    if (labels.empty()) {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument, "fruitless-twig: empty label map");
    }
    if (labels.width() > maxWidth_ || labels.height() > maxHeight_) {
        return PICKLINE_FAIL(ErrorCode::kCapacity,
                             "fruitless-twig: label map %dx%d exceeds the configured %dx%d",
                             labels.width(), labels.height(), maxWidth_, maxHeight_);
    }
    PICKLINE_TRY(checkSize(twigMask, labels.width(), labels.height(), "fruitless-twig: output"));
    width_ = labels.width();
    height_ = labels.height();
    stats_ = {};
    labelCount_ = 0;
    parent_[0] = 0;
    countFruitAlongRows(labels);
    std::fill_n(columnCount_.begin(), static_cast<std::size_t>(width_), std::uint16_t{0});
    for (int y = 0; y < std::min(radius_, height_); ++y) {
        const std::uint8_t* in = rowHasFruit_.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(width_);
        for (int x = 0; x < width_; ++x) columnCount_[static_cast<std::size_t>(x)] = static_cast<std::uint16_t>(columnCount_[static_cast<std::size_t>(x)] + in[x]);
    }
    for (int y = 0; y < height_; ++y) {
        slideColumnWindow(y);
        labelRow(labels, y);
    }
    resolve();
    const auto w = static_cast<std::size_t>(width_);
    const std::uint64_t twigBytes = 0x0101010101010101ull * params_.twigLabel;
    stats_.keptX0 = width_;
    // Sizes and tables in locals: the byte stores to the mask may alias the members.
    const int width = width_, height = height_;
    const std::uint32_t* parent = parent_.data();
    const std::uint8_t* fruitful = fruitful_.data();
    for (int y = 0; y < height; ++y) {
        const std::uint32_t* row = labels_.data() + static_cast<std::size_t>(y) * w;
        std::uint8_t* out = twigMask.row(y);
        const std::uint8_t* in = labels.row(y);
        int lo = width, hi = -1;
        for (int x = 0; x < width; ++x) {
            if (x + 8 <= width && !hasByte(in + x, twigBytes)) {
                std::memset(out + x, 0, 8);
                x += 7;
                continue;
            }
            const bool kept = row[x] != 0 && fruitful[parent[row[x]]] != 0;
            out[x] = kept ? 1 : 0;
            if (kept) {
                lo = std::min(lo, x);
                hi = x;
            }
        }
        if (lo <= hi) {
            if (stats_.keptX1 < stats_.keptX0) stats_.keptY0 = y;
            stats_.keptX0 = std::min(stats_.keptX0, lo);
            stats_.keptX1 = std::max(stats_.keptX1, hi);
            stats_.keptY1 = y;
        }
    }
    return {};
}

}  // namespace pickline::morphology
