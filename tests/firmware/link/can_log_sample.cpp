// Writes a candump log of known messages through the firmware's can-log link, and a JSON file of
// the physical values each decoded signal must have. check_can_log.py compares the two.
#include <cstdio>
#include <cstring>
#include <string>

#include "firmware/link/controller_link.hpp"
#include "firmware/protocol/target_encoding.hpp"

using namespace pickline;

int main(int argc, char** argv) {
    if (argc != 4 || (std::strcmp(argv[1], "classic") != 0 && std::strcmp(argv[1], "fd") != 0)) {
        std::fprintf(stderr, "usage: pickline_can_log_sample classic|fd LOG JSON\n");
        return 2;
    }
    LinkOptions o;
    o.backend = LinkBackend::kCanLog;
    o.canLogPath = argv[2];
    o.canFd = std::strcmp(argv[1], "fd") == 0;
    auto link = openControllerLink(o);
    if (!link) {
        std::fprintf(stderr, "%s\n", link.error().message());
        return 1;
    }
    std::FILE* json = std::fopen(argv[3], "w");
    if (json == nullptr) return 1;
    std::fprintf(json, "[\n");
    bool first = true;
    auto expect = [&](const char* message, const std::string& fields) {
        std::fprintf(json, "%s  {\"message\": \"%s\", \"signals\": {%s}}", first ? "" : ",\n", message, fields.c_str());
        first = false;
    };
    for (int i = 0; i < 3; ++i) {
        PickingLine line;
        line.clusterId = i;
        line.p0_mm = {-120.5f + static_cast<float>(i), 80.25f, 950.0f};
        line.p1_mm = {-100.0f, 20.0f, 940.0f - static_cast<float>(i)};
        line.pickingPoint_mm = line.p1_mm;
        line.direction = (line.p1_mm - line.p0_mm).normalized();
        line.confidence = 0.7866f;
        line.support = 140u + static_cast<unsigned>(i);
        const pl_message m = encodeLine(line, 1000u + static_cast<unsigned>(i), static_cast<std::uint8_t>(i), nullptr);
        if (!(*link)->send(m)) return 1;
        const pl_line& l = m.u.line;
        char buf[1024];
        std::snprintf(buf, sizeof buf,
                      "\"p0_x\": %.1f, \"p0_y\": %.1f, \"p0_z\": %.1f, \"p1_x\": %.1f, \"p1_y\": %.1f, \"p1_z\": %.1f, "
                      "\"pick_x\": %.1f, \"pick_y\": %.1f, \"pick_z\": %.1f, \"dir_x\": %.4f, \"dir_y\": %.4f, \"dir_z\": %.4f, "
                      "\"frame_id\": %u, \"index\": %u, \"ref\": %u, \"support\": %u, \"confidence\": %.6f, \"cluster\": %u",
                      l.p0.x * 0.1, l.p0.y * 0.1, l.p0.z * 0.1, l.p1.x * 0.1, l.p1.y * 0.1, l.p1.z * 0.1,
                      l.pick.x * 0.1, l.pick.y * 0.1, l.pick.z * 0.1, l.direction.x * 1e-4, l.direction.y * 1e-4,
                      l.direction.z * 1e-4, l.frame_id, l.index, l.ref, l.support, l.confidence / 255.0, l.cluster);
        expect("LINE", buf);
    }
    FruitPose fruit;
    fruit.centre_mm = {33.3f, -44.4f, 777.7f};
    fruit.radius_mm = 36.5f;
    fruit.approach = Eigen::Vector3f(0.6f, 0.0f, -0.8f);
    fruit.branchId = 2;
    fruit.confidence = 0.93f;
    // The same fruit in the camera frame and, through a hand-eye transform (90 degrees about z,
    // then 0.4 m up and 0.25 m along y), in the robot base frame.
    RigidTransform baseFromCamera;
    baseFromCamera.rotation << 0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0;
    baseFromCamera.translation_mm = Eigen::Vector3d(0.0, 250.0, 400.0);
    const RigidTransform* const refs[] = {nullptr, &baseFromCamera};
    for (const RigidTransform* t : refs) {
    const pl_message fm = encodeFruit(fruit, 2000u, 0, t);
    if (t != nullptr && (fm.u.fruit.ref != PL_REF_BASE || fm.u.fruit.centre.x != 444 || fm.u.fruit.centre.y != 2833 ||
                         fm.u.fruit.centre.z != 11777)) {
        std::fprintf(stderr, "base-frame fruit at (%d, %d, %d) 0.1 mm, ref %u; expected (444, 2833, 11777), ref 1\n",
                     fm.u.fruit.centre.x, fm.u.fruit.centre.y, fm.u.fruit.centre.z, fm.u.fruit.ref);
        return 1;
    }
    if (!(*link)->send(fm)) return 1;
    {
        const pl_fruit& f = fm.u.fruit;
        char buf[1024];
        std::snprintf(buf, sizeof buf,
                      "\"centre_x\": %.1f, \"centre_y\": %.1f, \"centre_z\": %.1f, \"approach_x\": %.4f, \"approach_y\": %.4f, "
                      "\"approach_z\": %.4f, \"frame_id\": %u, \"index\": %u, \"ref\": %u, \"radius\": %.1f, \"branch\": %u, "
                      "\"confidence\": %.6f, \"flags\": %u",
                      f.centre.x * 0.1, f.centre.y * 0.1, f.centre.z * 0.1, f.approach.x * 1e-4, f.approach.y * 1e-4,
                      f.approach.z * 1e-4, f.frame_id, f.index, f.ref, f.radius * 0.1, f.branch, f.confidence / 255.0, f.flags);
        expect("FRUIT", buf);
    }
    }
    pl_message hb{};
    hb.type = PL_MSG_HEARTBEAT;
    hb.u.heartbeat = {123456u, PL_STATE_RUNNING, PL_PROFILE_LITCHI_BRANCH, 42u, PL_FAULT_NONE, 45u, 2u, 1u, 0x0410u};
    if (!(*link)->send(hb)) return 1;
    expect("HEARTBEAT", "\"uptime_ms\": 123456, \"state\": 1, \"profile\": 1, \"frames_processed\": 42, \"active_fault\": 0, \"frames_captured\": 45, \"frame_errors\": 2, \"frames_dropped\": 1, \"fault_bits\": 1040");
    pl_message fault{};
    fault.type = PL_MSG_FAULT;
    fault.u.fault = {PL_FAULT_CAMERA_TIMEOUT, 1, 2, 3, 77u, 110};
    if (!(*link)->send(fault)) return 1;
    expect("FAULT", "\"code\": 1, \"active\": 1, \"severity\": 2, \"count\": 3, \"frame_id\": 77, \"detail\": 110");
    // A survey's answer: FRAME with its survey id, then a bunch in both frames with its PCA box.
    pl_message frame{};
    frame.type = PL_MSG_FRAME;
    frame.u.frame = {3001u, PL_FRAME_OK, PL_PROFILE_BUNCH_SURVEY, 5000u, 0, 0, 1, 38, 17, 0};
    if (!(*link)->send(frame)) return 1;
    expect("FRAME", "\"frame_id\": 3001, \"status\": 0, \"profile\": 4, \"t_ms\": 5000, \"line_count\": 0, \"fruit_count\": 0, \"bunch_count\": 1, \"latency_ms\": 38, \"survey_id\": 17, \"bunch_index\": 0");
    BunchTarget bunch;
    bunch.boxMin_mm = {-60.0f, -40.5f, 1050.0f};
    bunch.boxMax_mm = {55.0f, 70.0f, 1120.0f};
    bunch.fruitCount = 11;
    bunch.order = 0;
    bunch.approach_mm = {-2.5f, -40.5f, 950.0f};
    bunch.approachRobot_mm = baseFromCamera.apply(bunch.approach_mm.cast<double>()).cast<float>();
    bunch.hasRobotFrame = true;
    bunch.obbCentre_mm = {-1.25f, 14.75f, 1085.0f};
    bunch.obbAxes << 0.6f, 0.0f, 0.8f, 0.0f, 1.0f, 0.0f, -0.8f, 0.0f, 0.6f;
    bunch.obbHalfExtent_mm = {62.5f, 55.25f, 20.0f};
    const pl_message bm = encodeBunch(bunch, 3001u, 0, 17);
    if (!(*link)->send(bm)) return 1;
    {
        const pl_bunch& b = bm.u.bunch;
        char buf[2048];
        std::snprintf(buf, sizeof buf,
                      "\"box_min_x\": %.1f, \"box_min_y\": %.1f, \"box_min_z\": %.1f, \"box_max_x\": %.1f, \"box_max_y\": %.1f, "
                      "\"box_max_z\": %.1f, \"approach_x\": %.1f, \"approach_y\": %.1f, \"approach_z\": %.1f, "
                      "\"frame_id\": %u, \"index\": %u, \"ref\": %u, "
                      "\"approach_base_x\": %.1f, \"approach_base_y\": %.1f, \"approach_base_z\": %.1f, "
                      "\"obb_centre_x\": %.1f, \"obb_centre_y\": %.1f, \"obb_centre_z\": %.1f, "
                      "\"obb_half_x\": %.1f, \"obb_half_y\": %.1f, \"obb_half_z\": %.1f, "
                      "\"obb_axis0_x\": %.4f, \"obb_axis0_y\": %.4f, \"obb_axis0_z\": %.4f, "
                      "\"obb_axis1_x\": %.4f, \"obb_axis1_y\": %.4f, \"obb_axis1_z\": %.4f, "
                      "\"fruit_count\": %u, \"order\": %u, \"survey_id\": %u, \"flags\": %u",
                      b.box_min.x * 0.1, b.box_min.y * 0.1, b.box_min.z * 0.1, b.box_max.x * 0.1, b.box_max.y * 0.1,
                      b.box_max.z * 0.1, b.approach.x * 0.1, b.approach.y * 0.1, b.approach.z * 0.1, b.frame_id,
                      b.index, b.ref, b.approach_base.x * 0.1, b.approach_base.y * 0.1, b.approach_base.z * 0.1,
                      b.obb_centre.x * 0.1, b.obb_centre.y * 0.1, b.obb_centre.z * 0.1, b.obb_half.x * 0.1,
                      b.obb_half.y * 0.1, b.obb_half.z * 0.1, b.obb_axis0.x * 1e-4, b.obb_axis0.y * 1e-4,
                      b.obb_axis0.z * 1e-4, b.obb_axis1.x * 1e-4, b.obb_axis1.y * 1e-4, b.obb_axis1.z * 1e-4,
                      b.fruit_count, b.order, b.survey_id, b.flags);
        expect("BUNCH", buf);
    }
    // The close shot of that survey's bunch 3: FRAME names the survey and the bunch.
    pl_message shot{};
    shot.type = PL_MSG_FRAME;
    shot.u.frame = {3002u, PL_FRAME_OK, PL_PROFILE_STEM_CLOSE, 5400u, 1, 0, 0, 21, 17, 3};
    if (!(*link)->send(shot)) return 1;
    expect("FRAME", "\"frame_id\": 3002, \"status\": 0, \"profile\": 5, \"t_ms\": 5400, \"line_count\": 1, \"fruit_count\": 0, \"bunch_count\": 0, \"latency_ms\": 21, \"survey_id\": 17, \"bunch_index\": 3");
    std::fprintf(json, "\n]\n");
    std::fclose(json);
    return 0;
}
