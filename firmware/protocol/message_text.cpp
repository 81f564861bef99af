#include "firmware/protocol/message_text.hpp"

#include <cstdio>
#include <cstring>

namespace pickline {

const char* messageTypeName(std::uint8_t type) noexcept {
    switch (type) {
        case PL_MSG_FAULT: return "FAULT";
        case PL_MSG_COMMAND: return "COMMAND";
        case PL_MSG_ACK: return "ACK";
        case PL_MSG_HEARTBEAT: return "HEARTBEAT";
        case PL_MSG_FRAME: return "FRAME";
        case PL_MSG_LINE: return "LINE";
        case PL_MSG_FRUIT: return "FRUIT";
        case PL_MSG_BUNCH: return "BUNCH";
        default: return "UNKNOWN";
    }
}

const char* faultCodeName(std::uint16_t code) noexcept {
    static const char* const kNames[] = {"none", "camera_timeout", "camera_lost", "bad_frame",
                                         "pipeline", "capacity", "link_write", "link_bus_off",
                                         "config", "model", "frame_dropped", "bad_command",
                                         "link_peer_lost", "unknown_bunch", "request_timeout"};
    return code < sizeof kNames / sizeof kNames[0] ? kNames[code] : "unknown";
}

const char* commandName(std::uint8_t command) noexcept {
    switch (command) {
        case PL_CMD_TRIGGER: return "trigger";
        case PL_CMD_SELECT_PROFILE: return "select_profile";
        case PL_CMD_PAUSE: return "pause";
        case PL_CMD_RESUME: return "resume";
        case PL_CMD_CLEAR_FAULTS: return "clear_faults";
        case PL_CMD_PING: return "ping";
        case PL_CMD_SURVEY: return "survey";
        case PL_CMD_CLOSE_SHOT: return "close_shot";
        default: return "unknown";
    }
}

const char* profileName(std::uint8_t profile) noexcept {
    static const char* const kNames[] = {"none", "litchi_branch", "guava_pose", "citrus_fruit",
                                         "bunch_survey", "stem_close", "inspect"};
    return profile < sizeof kNames / sizeof kNames[0] ? kNames[profile] : "unknown";
}

std::uint8_t profileIdOf(const char* name) noexcept {
    for (std::uint8_t id = 1; id <= PL_PROFILE_INSPECT; ++id) {
        if (std::strcmp(name, profileName(id)) == 0) return id;
    }
    return PL_PROFILE_NONE;
}

namespace {

const char* refName(std::uint8_t ref) noexcept {
    return (ref & 0x7Fu) == PL_REF_BASE ? "base" : "camera";
}

double mm(std::int16_t v) noexcept { return v * 0.1; }
double unit(std::int16_t v) noexcept { return v * 1e-4; }

}  // namespace

std::size_t describeMessage(const pl_message& m, char* out, std::size_t capacity) noexcept {
    if (capacity == 0) return 0;
    int n = 0;
    switch (m.type) {
        case PL_MSG_FAULT: {
            const pl_fault& f = m.u.fault;
            n = std::snprintf(out, capacity, "FAULT %s code=%u(%s) severity=%u count=%u frame=%u detail=%u",
                              f.active ? "raised" : "cleared", f.code, faultCodeName(f.code), f.severity,
                              f.count, f.frame_id, f.detail);
            break;
        }
        case PL_MSG_COMMAND:
            n = std::snprintf(out, capacity, "COMMAND %s arg=%u token=%u", commandName(m.u.command.command),
                              m.u.command.arg, m.u.command.token);
            if (m.u.command.survey_id != 0 && n >= 0 && static_cast<std::size_t>(n) < capacity) {
                const int more = std::snprintf(out + n, capacity - static_cast<std::size_t>(n), " survey=%u",
                                               m.u.command.survey_id);
                n = more < 0 ? more : n + more;
            }
            break;
        case PL_MSG_ACK:
            n = std::snprintf(out, capacity, "ACK %s result=%u token=%u", commandName(m.u.ack.command),
                              m.u.ack.result, m.u.ack.token);
            break;
        case PL_MSG_HEARTBEAT: {
            const pl_heartbeat& h = m.u.heartbeat;
            static const char* const kStates[] = {"starting", "running", "paused", "fault"};
            n = std::snprintf(out, capacity,
                              "HEARTBEAT uptime=%.3fs state=%s profile=%s processed=%u captured=%u errors=%u "
                              "dropped=%u fault=%s faults=0x%04x",
                              h.uptime_ms / 1000.0, h.state < 4 ? kStates[h.state] : "unknown",
                              profileName(h.profile), h.frames_processed, h.frames_captured, h.frame_errors,
                              h.frames_dropped, faultCodeName(h.active_fault), h.fault_bits);
            break;
        }
        case PL_MSG_FRAME: {
            const pl_frame& f = m.u.frame;
            static const char* const kStatus[] = {"ok", "error", "partial"};
            n = std::snprintf(out, capacity,
                              "FRAME %u %s profile=%s t=%ums lines=%u fruits=%u bunches=%u latency=%ums survey=%u",
                              f.frame_id, f.status < 3 ? kStatus[f.status] : "unknown", profileName(f.profile),
                              f.t_ms, f.line_count, f.fruit_count, f.bunch_count, f.latency_ms, f.survey_id);
            if (f.profile == PL_PROFILE_STEM_CLOSE && f.survey_id != 0 && n >= 0 &&
                static_cast<std::size_t>(n) < capacity) {
                // a close shot: the bunch of that survey it looked at
                const int more = std::snprintf(out + n, capacity - static_cast<std::size_t>(n), " bunch=%u",
                                               f.bunch_index);
                n = more < 0 ? more : n + more;
            }
            break;
        }
        case PL_MSG_LINE: {
            const pl_line& l = m.u.line;
            n = std::snprintf(out, capacity,
                              "LINE frame=%u #%u %s%s p0=(%.1f,%.1f,%.1f)mm p1=(%.1f,%.1f,%.1f)mm "
                              "pick=(%.1f,%.1f,%.1f)mm dir=(%.4f,%.4f,%.4f) conf=%.2f support=%u cluster=%u",
                              l.frame_id, l.index, refName(l.ref), (l.ref & PL_FLAG_SATURATED) ? " saturated" : "",
                              mm(l.p0.x), mm(l.p0.y), mm(l.p0.z), mm(l.p1.x), mm(l.p1.y), mm(l.p1.z),
                              mm(l.pick.x), mm(l.pick.y), mm(l.pick.z), unit(l.direction.x),
                              unit(l.direction.y), unit(l.direction.z), l.confidence / 255.0, l.support,
                              l.cluster);
            break;
        }
        case PL_MSG_FRUIT: {
            const pl_fruit& f = m.u.fruit;
            n = std::snprintf(out, capacity,
                              "FRUIT frame=%u #%u %s%s centre=(%.1f,%.1f,%.1f)mm r=%.1fmm "
                              "approach=(%.4f,%.4f,%.4f) branch=%d conf=%.2f%s",
                              f.frame_id, f.index, refName(f.ref), (f.ref & PL_FLAG_SATURATED) ? " saturated" : "",
                              mm(f.centre.x), mm(f.centre.y), mm(f.centre.z), f.radius * 0.1,
                              unit(f.approach.x), unit(f.approach.y), unit(f.approach.z),
                              f.branch == PL_NO_BRANCH_ID ? -1 : static_cast<int>(f.branch), f.confidence / 255.0,
                              (f.flags & PL_FRUIT_NO_BRANCH) ? " no-branch" : "");
            break;
        }
        case PL_MSG_BUNCH: {
            const pl_bunch& b = m.u.bunch;
            char base[64];
            if ((b.flags & PL_BUNCH_NO_BASE) != 0) {
                std::snprintf(base, sizeof base, "none");
            } else {
                std::snprintf(base, sizeof base, "(%.1f,%.1f,%.1f)mm%s", mm(b.approach_base.x), mm(b.approach_base.y),
                              mm(b.approach_base.z), (b.flags & PL_BUNCH_BASE_SATURATED) ? " saturated" : "");
            }
            n = std::snprintf(out, capacity,
                              "BUNCH survey=%u frame=%u #%u %s%s box=(%.1f,%.1f,%.1f)..(%.1f,%.1f,%.1f)mm "
                              "approach=(%.1f,%.1f,%.1f)mm approach_base=%s fruits=%u order=%u "
                              "obb centre=(%.1f,%.1f,%.1f)mm half=(%.1f,%.1f,%.1f)mm axis0=(%.4f,%.4f,%.4f) "
                              "axis1=(%.4f,%.4f,%.4f)",
                              b.survey_id, b.frame_id, b.index, refName(b.ref),
                              (b.ref & PL_FLAG_SATURATED) ? " saturated" : "", mm(b.box_min.x), mm(b.box_min.y),
                              mm(b.box_min.z), mm(b.box_max.x), mm(b.box_max.y), mm(b.box_max.z),
                              mm(b.approach.x), mm(b.approach.y), mm(b.approach.z), base, b.fruit_count, b.order,
                              mm(b.obb_centre.x), mm(b.obb_centre.y), mm(b.obb_centre.z), mm(b.obb_half.x),
                              mm(b.obb_half.y), mm(b.obb_half.z), unit(b.obb_axis0.x), unit(b.obb_axis0.y),
                              unit(b.obb_axis0.z), unit(b.obb_axis1.x), unit(b.obb_axis1.y), unit(b.obb_axis1.z));
            break;
        }
        default:
            n = std::snprintf(out, capacity, "UNKNOWN type=%u", m.type);
            break;
    }
    if (n < 0) {
        out[0] = '\0';
        return 0;
    }
    return static_cast<std::size_t>(n) < capacity ? static_cast<std::size_t>(n) : capacity - 1;
}

}  // namespace pickline
