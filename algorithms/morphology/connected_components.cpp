#include "algorithms/morphology/connected_components.hpp"

namespace pickline::morphology {

Status ConnectedComponents::configure(const ComponentParams& params, int maxWidth, int maxHeight,
                                      Arena& arena) noexcept {
    if (maxWidth <= 0 || maxHeight <= 0 || maxWidth > 16384 || maxHeight > 16384) {
        return PICKLINE_FAIL(
            ErrorCode::kInvalidArgument,
            "connected components: largest image %dx%d must be 1..16384 on each side", maxWidth,
            maxHeight);
    }
    if (params.maxComponents < 1 || params.maxComponents >= kDropped) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange,
                             "connected components: maxComponents %u must be 1..%u",
                             params.maxComponents, static_cast<unsigned>(kDropped) - 1u);
    }
    const std::size_t pixels =
        static_cast<std::size_t>(maxWidth) * static_cast<std::size_t>(maxHeight);
    auto labels = arena.allocate<std::uint16_t>(pixels, "connected_components.labels");
    if (!labels) return std::unexpected(labels.error());
    auto queue = arena.allocate<std::uint32_t>(pixels, "connected_components.queue");
    if (!queue) return std::unexpected(queue.error());
    auto table = arena.allocate<Component>(params.maxComponents, "connected_components.table");
    if (!table) return std::unexpected(table.error());
    params_ = params;
    maxWidth_ = maxWidth;
    maxHeight_ = maxHeight;
    labelStorage_ = *labels;
    queue_ = *queue;
    components_ = *table;
    count_ = 0;
    return {};
}

void ConnectedComponents::flood(ConstLabelView image, const LabelSet& set, int sx, int sy,
                                std::uint16_t value, Component& c) noexcept {
    const int w = image.width();
    const int h = image.height();
    const auto uw = static_cast<std::uint32_t>(w);
    std::uint32_t head = 0;
    std::uint32_t tail = 0;
    const std::uint32_t start =
        static_cast<std::uint32_t>(sy) * uw + static_cast<std::uint32_t>(sx);
    labels_.at(sx, sy) = value;
    queue_[tail++] = start;
    c = Component{sx, sy, sx, sy, 0, 0.0, 0.0, start};
    while (head < tail) {
        const std::uint32_t p = queue_[head++];
        const int x = static_cast<int>(p % uw);
        const int y = static_cast<int>(p / uw);
        ++c.area;
        c.sumX += x;
        c.sumY += y;
        if (x < c.x0) c.x0 = x;
        if (x > c.x1) c.x1 = x;
        if (y > c.y1) c.y1 = y;  // the flood starts on the top row, so y0 stays
        const int ya = y > 0 ? y - 1 : y;
        const int yb = y + 1 < h ? y + 1 : y;
        const int xa = x > 0 ? x - 1 : x;
        const int xb = x + 1 < w ? x + 1 : x;
        for (int ny = ya; ny <= yb; ++ny) {
            const std::uint8_t* row = image.row(ny);
            std::uint16_t* out = labels_.row(ny);
            for (int nx = xa; nx <= xb; ++nx) {
                if (out[nx] != 0 || !set.member[row[nx]]) continue;
                out[nx] = value;
                queue_[tail++] =
                    static_cast<std::uint32_t>(ny) * uw + static_cast<std::uint32_t>(nx);
            }
        }
    }
}

void ConnectedComponents::mark(std::uint32_t pixels, std::uint16_t value) noexcept {
    const auto uw = static_cast<std::uint32_t>(labels_.width());
    for (std::uint32_t i = 0; i < pixels; ++i) {
        const std::uint32_t p = queue_[i];
        labels_.at(static_cast<int>(p % uw), static_cast<int>(p / uw)) = value;
    }
}

Expected<ComponentStats> ConnectedComponents::process(ConstLabelView image,
                                                      const LabelSet& set) noexcept {
    if (labelStorage_.empty()) {
        return PICKLINE_FAIL(ErrorCode::kInternal,
                             "connected components: process before configure");
    }
    if (image.empty() || image.width() > maxWidth_ || image.height() > maxHeight_) {
        return PICKLINE_FAIL(
            ErrorCode::kFormat,
            "connected components: image %dx%d is empty or larger than the configured %dx%d",
            image.width(), image.height(), maxWidth_, maxHeight_);
    }
    const int w = image.width();
    const int h = image.height();
    labels_ = ImageView<std::uint16_t>::packed(labelStorage_.data(), w, h);
    for (int y = 0; y < h; ++y) {
        std::uint16_t* out = labels_.row(y);
        for (int x = 0; x < w; ++x) out[x] = 0;
    }
    count_ = 0;
    ComponentStats stats;
    for (int y = 0; y < h; ++y) {
        const std::uint8_t* row = image.row(y);
        for (int x = 0; x < w; ++x) {
            if (!set.member[row[x]] || labels_.at(x, y) != 0) continue;
            const bool room = count_ < params_.maxComponents;
            const auto value = room ? static_cast<std::uint16_t>(count_ + 1) : kDropped;
            Component c;
            flood(image, set, x, y, value, c);
            stats.memberPixels += c.area;
            if (!room) {
                ++stats.droppedOverflow;
            } else if (c.area < params_.minArea) {
                mark(c.area, kDropped);
                ++stats.droppedSmall;
            } else {
                components_[count_++] = c;
            }
        }
    }
    stats.components = static_cast<std::uint32_t>(count_);
    return stats;
}

}  // namespace pickline::morphology
