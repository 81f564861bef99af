#include "algorithms/core/point_cloud.hpp"

namespace pickline {

Expected<PointCloud> PointCloud::create(Arena& arena, std::size_t capacity, const char* name) noexcept {
    if (capacity == 0) {
        return PICKLINE_FAIL(ErrorCode::kInvalidArgument, "%s: point capacity must be positive", name);
    }
    auto x = arena.allocate<float>(capacity, name);
    if (!x) return std::unexpected(x.error());
    auto y = arena.allocate<float>(capacity, name);
    if (!y) return std::unexpected(y.error());
    auto z = arena.allocate<float>(capacity, name);
    if (!z) return std::unexpected(z.error());
    auto pixel = arena.allocate<std::uint32_t>(capacity, name);
    if (!pixel) return std::unexpected(pixel.error());
    PointCloud cloud;
    cloud.x_ = x->data();
    cloud.y_ = y->data();
    cloud.z_ = z->data();
    cloud.pixel_ = pixel->data();
    cloud.capacity_ = capacity;
    return cloud;
}

}  // namespace pickline
