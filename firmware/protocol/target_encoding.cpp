#include "firmware/protocol/target_encoding.hpp"

#include <cmath>

namespace pickline {

std::int16_t toDecimillimetres(float value_mm, bool* saturated) noexcept {
    const double scaled = static_cast<double>(value_mm) * 10.0;
    if (!std::isfinite(scaled)) {
        if (saturated != nullptr) *saturated = true;
        return 0;
    }
    const double rounded = std::round(scaled);
    if (rounded > 32767.0 || rounded < -32768.0) {
        if (saturated != nullptr) *saturated = true;
        return rounded > 0 ? std::int16_t{32767} : std::int16_t{-32768};
    }
    return static_cast<std::int16_t>(rounded);
}

std::int16_t toUnit1e4(float component) noexcept {
    if (!std::isfinite(component)) return 0;
    const double c = component > 1.0f ? 1.0 : (component < -1.0f ? -1.0 : static_cast<double>(component));
    return static_cast<std::int16_t>(std::round(c * 10000.0));
}

std::uint8_t toConfidence255(float confidence) noexcept {
    if (!(confidence > 0.0f)) return 0;
    if (confidence >= 1.0f) return 255;
    return static_cast<std::uint8_t>(std::round(static_cast<double>(confidence) * 255.0));
}

float fromDecimillimetres(std::int16_t v) noexcept { return static_cast<float>(v) * 0.1f; }
float fromUnit1e4(std::int16_t v) noexcept { return static_cast<float>(v) * 1e-4f; }

namespace {

pl_vec3 point(const Eigen::Vector3f& p_mm, const RigidTransform* t, bool* saturated) noexcept {
    Eigen::Vector3f p = p_mm;
    if (t != nullptr) p = t->apply(p_mm.cast<double>()).cast<float>();
    return {toDecimillimetres(p.x(), saturated), toDecimillimetres(p.y(), saturated),
            toDecimillimetres(p.z(), saturated)};
}

pl_vec3 direction(const Eigen::Vector3f& d, const RigidTransform* t) noexcept {
    Eigen::Vector3f v = d;
    if (t != nullptr) v = t->rotate(d.cast<double>()).cast<float>();
    return {toUnit1e4(v.x()), toUnit1e4(v.y()), toUnit1e4(v.z())};
}

}  // namespace

pl_message encodeLine(const PickingLine& line, std::uint32_t frameId, std::uint8_t index,
                      const RigidTransform* baseFromCamera) noexcept {
    pl_message m{};
    m.type = PL_MSG_LINE;
    bool saturated = false;
    m.u.line.frame_id = frameId;
    m.u.line.index = index;
    m.u.line.p0 = point(line.p0_mm, baseFromCamera, &saturated);
    m.u.line.p1 = point(line.p1_mm, baseFromCamera, &saturated);
    m.u.line.pick = point(line.pickingPoint_mm, baseFromCamera, &saturated);
    m.u.line.direction = direction(line.direction, baseFromCamera);
    m.u.line.support = line.support > 0xFFFFu ? std::uint16_t{0xFFFF} : static_cast<std::uint16_t>(line.support);
    m.u.line.confidence = toConfidence255(line.confidence);
    m.u.line.cluster = line.clusterId < 0 || line.clusterId > 254 ? std::uint8_t{255}
                                                                   : static_cast<std::uint8_t>(line.clusterId);
    m.u.line.ref = static_cast<std::uint8_t>((baseFromCamera != nullptr ? PL_REF_BASE : PL_REF_CAMERA) |
                                             (saturated ? PL_FLAG_SATURATED : 0u));
    return m;
}

pl_message encodeFruit(const FruitPose& fruit, std::uint32_t frameId, std::uint8_t index,
                       const RigidTransform* baseFromCamera) noexcept {
    pl_message m{};
    m.type = PL_MSG_FRUIT;
    bool saturated = false;
    m.u.fruit.frame_id = frameId;
    m.u.fruit.index = index;
    m.u.fruit.centre = point(fruit.centre_mm, baseFromCamera, &saturated);
    m.u.fruit.approach = direction(fruit.approach, baseFromCamera);
    const double r = std::round(static_cast<double>(fruit.radius_mm) * 10.0);
    m.u.fruit.radius = !(r > 0.0) ? std::uint16_t{0} : (r > 65535.0 ? std::uint16_t{65535} : static_cast<std::uint16_t>(r));
    m.u.fruit.branch = fruit.branchId < 0 || fruit.branchId > 254 ? std::uint8_t{PL_NO_BRANCH_ID}
                                                                  : static_cast<std::uint8_t>(fruit.branchId);
    m.u.fruit.confidence = toConfidence255(fruit.confidence);
    m.u.fruit.flags = (fruit.flags & kFruitPoseNoBranch) != 0 ? std::uint8_t{PL_FRUIT_NO_BRANCH} : std::uint8_t{0};
    m.u.fruit.ref = static_cast<std::uint8_t>((baseFromCamera != nullptr ? PL_REF_BASE : PL_REF_CAMERA) |
                                              (saturated ? PL_FLAG_SATURATED : 0u));
    return m;
}

pl_message encodeBunch(const BunchTarget& bunch, std::uint32_t frameId, std::uint8_t index,
                       std::uint16_t surveyId) noexcept {
    pl_message m{};
    m.type = PL_MSG_BUNCH;
    pl_bunch& b = m.u.bunch;
    bool saturated = false;
    b.frame_id = frameId;
    b.index = index;
    b.survey_id = surveyId;
    b.box_min = point(bunch.boxMin_mm, nullptr, &saturated);
    b.box_max = point(bunch.boxMax_mm, nullptr, &saturated);
    b.approach = point(bunch.approach_mm, nullptr, &saturated);
    b.obb_centre = point(bunch.obbCentre_mm, nullptr, &saturated);
    // Half extents are lengths: negative (never, from PCA) reads as 0, too long clips.
    const Eigen::Vector3f half = bunch.obbHalfExtent_mm.cwiseMax(0.0f);
    b.obb_half = point(half, nullptr, &saturated);
    b.obb_axis0 = direction(bunch.obbAxes.col(0), nullptr);
    b.obb_axis1 = direction(bunch.obbAxes.col(1), nullptr);
    b.fruit_count = bunch.fruitCount > 255u ? std::uint8_t{255} : static_cast<std::uint8_t>(bunch.fruitCount);
    b.order = bunch.order < 0 || bunch.order > 255 ? std::uint8_t{255} : static_cast<std::uint8_t>(bunch.order);
    if (bunch.hasRobotFrame) {
        bool baseSaturated = false;
        b.approach_base = point(bunch.approachRobot_mm, nullptr, &baseSaturated);
        if (baseSaturated) b.flags = static_cast<std::uint8_t>(b.flags | PL_BUNCH_BASE_SATURATED);
    } else {
        b.flags = static_cast<std::uint8_t>(b.flags | PL_BUNCH_NO_BASE);
    }
    b.ref = static_cast<std::uint8_t>(PL_REF_CAMERA | (saturated ? PL_FLAG_SATURATED : 0u));
    return m;
}

}  // namespace pickline
