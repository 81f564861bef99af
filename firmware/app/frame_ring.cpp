#include "firmware/app/frame_ring.hpp"

namespace pickline {

namespace {

template <typename Pixel>
Expected<ImageView<Pixel>> carveImage(Arena& arena, int width, int height, const char* name) noexcept {
    const std::size_t count = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
    auto pixels = arena.allocate<Pixel>(count, name);
    if (!pixels) return std::unexpected(pixels.error());
    // Sizing arenas hand out null spans: keep the geometry, never touch the pixels.
    return ImageView<Pixel>::unchecked(pixels->data(), width, height,
                                       static_cast<std::size_t>(width) * sizeof(Pixel));
}

}  // namespace

Status FrameRing::configure(const FrameRingOptions& options, const CameraFormat& format,
                            Arena& arena) noexcept {
    if (options.slots < kMinSlots || options.slots > kMaxSlots) {
        return PICKLINE_FAIL(ErrorCode::kOutOfRange, "frame ring: %d slots; %d to %d allowed",
                             options.slots, kMinSlots, kMaxSlots);
    }
    auto slots = arena.allocate<FrameSlot>(static_cast<std::size_t>(options.slots), "frame_ring.slots");
    if (!slots) return std::unexpected(slots.error());
    slots_ = *slots;
    const std::size_t before = arena.used();
    const bool real = !arena.isSizing();
    for (std::size_t i = 0; i < slots_.size(); ++i) {
        auto colour = carveImage<Rgb8>(arena, format.colourWidth, format.colourHeight, "frame_ring.colour");
        if (!colour) return std::unexpected(colour.error());
        auto depth = carveImage<std::uint16_t>(arena, format.depthWidth, format.depthHeight, "frame_ring.depth");
        if (!depth) return std::unexpected(depth.error());
        RgbdFrame frame;
        frame.colour = *colour;
        frame.depth = *depth;
        if (options.labels) {
            auto labels = carveImage<std::uint8_t>(arena, format.colourWidth, format.colourHeight, "frame_ring.labels");
            if (!labels) return std::unexpected(labels.error());
            frame.labels = *labels;
        }
        if (options.instances) {
            auto instances = carveImage<std::uint16_t>(arena, format.colourWidth, format.colourHeight,
                                                       "frame_ring.instances");
            if (!instances) return std::unexpected(instances.error());
            frame.instances = *instances;
        }
        if (real) slots_[i].frame = frame;  // a sizing span has no memory behind it
    }
    slotBytes_ = (arena.used() - before) / slots_.size();
    const auto capacity = static_cast<std::size_t>(options.slots);
    PICKLINE_TRY(filled_.configure(capacity, arena, "frame_ring.filled"));
    PICKLINE_TRY(empty_.configure(capacity, arena, "frame_ring.empty"));
    if (real) {
        for (std::uint32_t i = 0; i < slotCount(); ++i) empty_.push(i);
    }
    return {};
}

}  // namespace pickline
