#include "tools/scenegen/close_labels.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "algorithms/core/labels.hpp"

namespace pickline::scenegen {

namespace {

// Continuous colour-image position of a depth-frame point; false behind the camera.
bool project(const CameraModel& colour, const Pose& colourFromDepth, Vec3 p_mm, double& u, double& v, double& z) {
    const Vec3 c = colourFromDepth.apply(p_mm);
    if (c.z <= 1.0) return false;
    const Intrinsics& k = colour.intrinsics;
    u = k.fx * c.x / c.z + k.cx;
    v = k.fy * c.y / c.z + k.cy;
    z = c.z;
    return true;
}

struct Box {
    int u0, v0, u1, v1;  // inclusive
};

// True for the pixels of bunch `bunch`'s mask: its own and those of its forks.
bool inBunchMask(const Scene& scene, int bunch, std::uint16_t instance) {
    if (instance == bunch) return true;
    if (instance == 0) return false;
    const SceneObject& o = scene.objects[instance - 1u];
    return o.kind == ObjectKind::kStemBifurcation && o.bunch == bunch;
}

// Fills the holes of bunch `bunch`'s mask in `instances`: pixels inside its bounding box that no
// 4-connected path of pixels outside the mask joins to the box's border (so the 8-connected mask
// is hole-free) become the bunch's. Pixels of other bunches and their forks stay.
void fillHoles(const Scene& scene, int bunch, Box box, int width, std::vector<std::uint8_t>& labels,
               std::vector<std::uint16_t>& instances) {
    const int w = box.u1 - box.u0 + 1;
    const int h = box.v1 - box.v0 + 1;
    std::vector<std::uint8_t> outside(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), 0);
    auto at = [&](int u, int v) { return static_cast<std::size_t>(v) * static_cast<std::size_t>(width) + static_cast<std::size_t>(u); };
    auto local = [&](int u, int v) { return static_cast<std::size_t>(v - box.v0) * static_cast<std::size_t>(w) + static_cast<std::size_t>(u - box.u0); };
    std::vector<std::pair<int, int>> stack;  // explicit stack: no recursion
    auto seed = [&](int u, int v) {
        if (inBunchMask(scene, bunch, instances[at(u, v)]) || outside[local(u, v)] != 0) return;
        outside[local(u, v)] = 1;
        stack.emplace_back(u, v);
    };
    for (int u = box.u0; u <= box.u1; ++u) {
        seed(u, box.v0);
        seed(u, box.v1);
    }
    for (int v = box.v0; v <= box.v1; ++v) {
        seed(box.u0, v);
        seed(box.u1, v);
    }
    while (!stack.empty()) {
        const auto [u, v] = stack.back();
        stack.pop_back();
        if (u > box.u0) seed(u - 1, v);
        if (u < box.u1) seed(u + 1, v);
        if (v > box.v0) seed(u, v - 1);
        if (v < box.v1) seed(u, v + 1);
    }
    for (int v = box.v0; v <= box.v1; ++v) {
        for (int u = box.u0; u <= box.u1; ++u) {
            const std::size_t i = at(u, v);
            if (inBunchMask(scene, bunch, instances[i]) || outside[local(u, v)] != 0) continue;
            const std::uint16_t shown = instances[i];
            if (shown > 0 && scene.objects[shown - 1u].kind != ObjectKind::kBranch) continue;  // another bunch
            labels[i] = kLabelBunch;
            instances[i] = static_cast<std::uint16_t>(bunch);
        }
    }
}

// Fills the holes of every bunch's mask (its pixels and its forks'), each within its bounding box
// grown by a pixel.
void fillBunchHoles(const Scene& scene, int width, int height, std::vector<std::uint8_t>& labels,
                    std::vector<std::uint16_t>& instances) {
    std::vector<Box> boxes(scene.objects.size() + 1, Box{width, height, -1, -1});
    for (int v = 0; v < height; ++v) {
        for (int u = 0; u < width; ++u) {
            const std::uint16_t id = instances[static_cast<std::size_t>(v) * static_cast<std::size_t>(width) + static_cast<std::size_t>(u)];
            if (id == 0) continue;
            const SceneObject& o = scene.objects[id - 1u];
            const int bunch = o.kind == ObjectKind::kBunch ? o.id : o.kind == ObjectKind::kStemBifurcation ? o.bunch : 0;
            if (bunch == 0) continue;
            Box& b = boxes[static_cast<std::size_t>(bunch)];
            b = {std::min(b.u0, u), std::min(b.v0, v), std::max(b.u1, u), std::max(b.v1, v)};
        }
    }
    for (const SceneObject& o : scene.objects) {
        if (o.kind != ObjectKind::kBunch) continue;
        Box b = boxes[static_cast<std::size_t>(o.id)];
        if (b.u1 < b.u0) continue;
        b = {std::max(0, b.u0 - 1), std::max(0, b.v0 - 1), std::min(width - 1, b.u1 + 1), std::min(height - 1, b.v1 + 1)};
        fillHoles(scene, o.id, b, width, labels, instances);
    }
}

void labelBunches(const Scene& scene, int width, int height, const std::vector<std::uint16_t>& objects,
                  std::vector<std::uint8_t>& labels, std::vector<std::uint16_t>& instances) {
    for (std::size_t i = 0; i < objects.size(); ++i) {
        if (objects[i] == 0) continue;
        const int bunch = scene.objects[objects[i] - 1u].bunch;
        if (bunch == 0) continue;
        labels[i] = kLabelBunch;
        instances[i] = static_cast<std::uint16_t>(bunch);
    }
    fillBunchHoles(scene, width, height, labels, instances);
}

void labelFork(const SceneObject& fork, const CameraModel& colour, const Pose& colourFromDepth,
               const std::vector<std::uint16_t>& objects, const std::vector<float>& colourZ_mm,
               std::vector<std::uint8_t>& labels, std::vector<std::uint16_t>& instances) {
    const ForkQuad q = forkQuad(fork, colour, colourFromDepth);
    if (!q.valid || q.up_px < kMinForkReach_px) return;
    const int width = colour.intrinsics.width;
    const int height = colour.intrinsics.height;
    const int ju = static_cast<int>(std::floor(q.ju + 0.5));
    const int jv = static_cast<int>(std::floor(q.jv + 0.5));
    if (ju < 0 || jv < 0 || ju >= width || jv >= height) return;
    auto at = [&](int u, int v) { return static_cast<std::size_t>(v) * static_cast<std::size_t>(width) + static_cast<std::size_t>(u); };
    if (objects[at(ju, jv)] != fork.branch) return;  // the junction is hidden
    const double reach = std::max(q.up_px, q.down_px) + q.halfWidth_px + 1.0;
    const int u0 = std::max(0, static_cast<int>(std::floor(q.ju - reach)));
    const int u1 = std::min(width - 1, static_cast<int>(std::ceil(q.ju + reach)));
    const int v0 = std::max(0, static_cast<int>(std::floor(q.jv - reach)));
    const int v1 = std::min(height - 1, static_cast<int>(std::ceil(q.jv + reach)));
    const double nearest = q.junctionZ_mm - fork.forkRadius_mm - kForkOccluderMargin_mm;
    for (int v = v0; v <= v1; ++v) {
        for (int u = u0; u <= u1; ++u) {
            if (!insideForkQuad(q, u, v)) continue;
            const std::size_t i = at(u, v);
            if (static_cast<double>(colourZ_mm[i]) < nearest) continue;  // something in front of the fork
            labels[i] = kLabelStemBifurcation;
            instances[i] = static_cast<std::uint16_t>(fork.id);
        }
    }
}

}  // namespace

ForkQuad forkQuad(const SceneObject& fork, const CameraModel& colour, const Pose& colourFromDepth) {
    ForkQuad q;
    double tu = 0.0, tv = 0.0, tz = 0.0;
    if (fork.forkParent.size() < 2 || !project(colour, colourFromDepth, fork.centre_mm, q.ju, q.jv, q.junctionZ_mm) ||
        !project(colour, colourFromDepth, fork.forkParent.back(), tu, tv, tz)) {
        return q;
    }
    const double du = tu - q.ju;
    const double dv = tv - q.jv;
    const double length = std::sqrt(du * du + dv * dv);
    if (!(length > 1e-9)) return q;
    q.au = du / length;
    q.av = dv / length;
    q.up_px = length;
    q.down_px = 0.5 * length;
    // Wide enough for every sample of the parent and daughters within the reach, with its thickness.
    const double f = colour.intrinsics.fx;
    double half = fork.forkRadius_mm * f / q.junctionZ_mm;
    auto widen = [&](const std::vector<Vec3>& line) {
        for (const Vec3& p : line) {
            double u = 0.0, v = 0.0, z = 0.0;
            if (!project(colour, colourFromDepth, p, u, v, z)) continue;
            const double across = std::fabs(-(u - q.ju) * q.av + (v - q.jv) * q.au);
            half = std::max(half, across + fork.forkRadius_mm * f / z);
        }
    };
    widen(fork.forkParent);
    for (const std::vector<Vec3>& d : fork.forkDaughters) widen(d);
    q.halfWidth_px = half + 1.0;
    q.valid = true;
    return q;
}

bool insideForkQuad(const ForkQuad& q, double u, double v) noexcept {
    const double along = (u - q.ju) * q.au + (v - q.jv) * q.av;
    const double across = -(u - q.ju) * q.av + (v - q.jv) * q.au;
    return along >= -q.down_px && along <= q.up_px && std::fabs(across) <= q.halfWidth_px;
}

void labelCloseView(const Scene& scene, const CameraModel& colour, const Pose& colourFromDepth,
                    const std::vector<std::uint16_t>& objects, const std::vector<float>& colourZ_mm,
                    std::vector<std::uint8_t>& labels, std::vector<std::uint16_t>& instances) {
    labelBunches(scene, colour.intrinsics.width, colour.intrinsics.height, objects, labels, instances);
    // Lower forks first (they come after their main fork in id order), main forks last.
    for (auto it = scene.objects.rbegin(); it != scene.objects.rend(); ++it) {
        if (it->kind == ObjectKind::kStemBifurcation) labelFork(*it, colour, colourFromDepth, objects, colourZ_mm, labels, instances);
    }
    // A fork's quadrilateral may close a gap between two stems: the mask stays hole-free.
    fillBunchHoles(scene, colour.intrinsics.width, colour.intrinsics.height, labels, instances);
}

}  // namespace pickline::scenegen
