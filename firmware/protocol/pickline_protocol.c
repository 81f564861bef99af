/* pickline wire protocol, version 3: encoder and decoder. See pickline_protocol.h. */
#include "pickline_protocol.h"

/* ---- little-endian field access ---- */

static void put16(uint8_t* p, uint16_t v) {
    p[0] = (uint8_t)(v & 0xFFu);
    p[1] = (uint8_t)(v >> 8);
}
static void put32(uint8_t* p, uint32_t v) {
    put16(p, (uint16_t)(v & 0xFFFFu));
    put16(p + 2, (uint16_t)(v >> 16));
}
static uint16_t get16(const uint8_t* p) { return (uint16_t)(p[0] | (p[1] << 8)); }
static uint32_t get32(const uint8_t* p) { return (uint32_t)get16(p) | ((uint32_t)get16(p + 2) << 16); }
static void putVec(uint8_t* p, pl_vec3 v) {
    put16(p, (uint16_t)v.x);
    put16(p + 2, (uint16_t)v.y);
    put16(p + 4, (uint16_t)v.z);
}
static pl_vec3 getVec(const uint8_t* p) {
    pl_vec3 v;
    v.x = (int16_t)get16(p);
    v.y = (int16_t)get16(p + 2);
    v.z = (int16_t)get16(p + 4);
    return v;
}
static void zero(uint8_t* p, size_t n) {
    size_t i;
    for (i = 0; i < n; ++i) p[i] = 0;
}

/* Groups per type, indexed by pl_msg_type. */
static const uint8_t kGroups[PL_MSG_TYPE_COUNT] = {2, 1, 1, 4, 3, 6, 4, 10};

size_t pl_message_groups(uint8_t type) {
    return type < PL_MSG_TYPE_COUNT ? kGroups[type] : 0u;
}

/* Bytes used per type (the layouts below); the rest of the last group is reserved. */
static const uint8_t kUsedBytes[PL_MSG_TYPE_COUNT] = {12, 6, 4, 24, 17, 34, 23, 59};

size_t pl_message_used_bytes(uint8_t type) {
    return type < PL_MSG_TYPE_COUNT ? kUsedBytes[type] : 0u;
}

pl_ack_result pl_command_check(const pl_command* c) {
    if (c->command == PL_CMD_CLOSE_SHOT) {
        return c->survey_id != 0u ? PL_ACK_OK : PL_ACK_BAD_ARGUMENT;
    }
    if (c->survey_id != 0u) {
        return c->command >= PL_CMD_TRIGGER && c->command <= PL_CMD_SURVEY ? PL_ACK_BAD_ARGUMENT
                                                                           : PL_ACK_UNKNOWN_COMMAND;
    }
    switch (c->command) {
        case PL_CMD_SELECT_PROFILE:
            return c->arg >= PL_PROFILE_LITCHI_BRANCH && c->arg <= PL_PROFILE_INSPECT
                       ? PL_ACK_OK
                       : PL_ACK_BAD_ARGUMENT;
        case PL_CMD_TRIGGER:
        case PL_CMD_PAUSE:
        case PL_CMD_RESUME:
        case PL_CMD_CLEAR_FAULTS:
        case PL_CMD_PING:
        case PL_CMD_SURVEY:
            return c->arg == 0u ? PL_ACK_OK : PL_ACK_BAD_ARGUMENT;
        default:
            return PL_ACK_UNKNOWN_COMMAND;
    }
}

int pl_encode_payload(const pl_message* m, uint8_t* out, size_t capacity) {
    const size_t groups = pl_message_groups(m->type);
    const size_t bytes = groups * PL_GROUP_BYTES;
    uint8_t* g[PL_MAX_GROUPS];
    size_t i;
    if (groups == 0) return PL_E_TYPE;
    if (capacity < bytes) return PL_E_SPACE;
    zero(out, bytes);
    for (i = 0; i < PL_MAX_GROUPS; ++i) g[i] = out + i * PL_GROUP_BYTES;
    switch (m->type) {
        case PL_MSG_FAULT:
            put16(g[0], m->u.fault.code);
            g[0][2] = m->u.fault.active;
            g[0][3] = m->u.fault.severity;
            put16(g[0] + 4, m->u.fault.count);
            put32(g[1], m->u.fault.frame_id);
            put16(g[1] + 4, m->u.fault.detail);
            break;
        case PL_MSG_COMMAND:
            g[0][0] = m->u.command.command;
            g[0][1] = m->u.command.arg;
            put16(g[0] + 2, m->u.command.token);
            put16(g[0] + 4, m->u.command.survey_id);
            break;
        case PL_MSG_ACK:
            g[0][0] = m->u.ack.command;
            g[0][1] = m->u.ack.result;
            put16(g[0] + 2, m->u.ack.token);
            break;
        case PL_MSG_HEARTBEAT:
            put32(g[0], m->u.heartbeat.uptime_ms);
            g[0][4] = m->u.heartbeat.state;
            g[0][5] = m->u.heartbeat.profile;
            put32(g[1], m->u.heartbeat.frames_processed);
            put16(g[1] + 4, m->u.heartbeat.active_fault);
            put32(g[2], m->u.heartbeat.frames_captured);
            put16(g[2] + 4, m->u.heartbeat.frame_errors);
            put32(g[3], m->u.heartbeat.frames_dropped);
            put16(g[3] + 4, m->u.heartbeat.fault_bits);
            break;
        case PL_MSG_FRAME:
            put32(g[0], m->u.frame.frame_id);
            g[0][4] = m->u.frame.status;
            g[0][5] = m->u.frame.profile;
            put32(g[1], m->u.frame.t_ms);
            g[1][4] = m->u.frame.line_count;
            g[1][5] = m->u.frame.fruit_count;
            g[2][0] = m->u.frame.bunch_count;
            g[2][1] = m->u.frame.latency_ms;
            put16(g[2] + 2, m->u.frame.survey_id);
            g[2][4] = m->u.frame.bunch_index;
            break;
        case PL_MSG_LINE:
            putVec(g[0], m->u.line.p0);
            putVec(g[1], m->u.line.p1);
            putVec(g[2], m->u.line.pick);
            putVec(g[3], m->u.line.direction);
            put32(g[4], m->u.line.frame_id);
            g[4][4] = m->u.line.index;
            g[4][5] = m->u.line.ref;
            put16(g[5], m->u.line.support);
            g[5][2] = m->u.line.confidence;
            g[5][3] = m->u.line.cluster;
            break;
        case PL_MSG_FRUIT:
            putVec(g[0], m->u.fruit.centre);
            putVec(g[1], m->u.fruit.approach);
            put32(g[2], m->u.fruit.frame_id);
            g[2][4] = m->u.fruit.index;
            g[2][5] = m->u.fruit.ref;
            put16(g[3], m->u.fruit.radius);
            g[3][2] = m->u.fruit.branch;
            g[3][3] = m->u.fruit.confidence;
            g[3][4] = m->u.fruit.flags;
            break;
        case PL_MSG_BUNCH:
            putVec(g[0], m->u.bunch.box_min);
            putVec(g[1], m->u.bunch.box_max);
            putVec(g[2], m->u.bunch.approach);
            put32(g[3], m->u.bunch.frame_id);
            g[3][4] = m->u.bunch.index;
            g[3][5] = m->u.bunch.ref;
            putVec(g[4], m->u.bunch.approach_base);
            putVec(g[5], m->u.bunch.obb_centre);
            putVec(g[6], m->u.bunch.obb_half);
            putVec(g[7], m->u.bunch.obb_axis0);
            putVec(g[8], m->u.bunch.obb_axis1);
            g[9][0] = m->u.bunch.fruit_count;
            g[9][1] = m->u.bunch.order;
            put16(g[9] + 2, m->u.bunch.survey_id);
            g[9][4] = m->u.bunch.flags;
            break;
        default:
            return PL_E_TYPE;
    }
    return (int)bytes;
}

static int refValid(uint8_t ref) { return (ref & (uint8_t)~PL_FLAG_SATURATED) <= PL_REF_BASE; }
static int unitComponent(int16_t c) { return c >= -10000 && c <= 10000; }
static int unitValid(pl_vec3 v) { return unitComponent(v.x) && unitComponent(v.y) && unitComponent(v.z); }

int pl_decode_payload(uint8_t type, const uint8_t* in, size_t length, pl_message* m) {
    const size_t groups = pl_message_groups(type);
    const uint8_t* g[PL_MAX_GROUPS];
    size_t i;
    if (groups == 0) return PL_E_TYPE;
    if (length != groups * PL_GROUP_BYTES) return PL_E_LENGTH;
    for (i = kUsedBytes[type]; i < length; ++i) {
        if (in[i] != 0u) return PL_E_VALUE;
    }
    for (i = 0; i < PL_MAX_GROUPS; ++i) g[i] = in + (i < groups ? i : 0) * PL_GROUP_BYTES;
    m->type = type;
    switch (type) {
        case PL_MSG_FAULT:
            m->u.fault.code = get16(g[0]);
            m->u.fault.active = g[0][2];
            m->u.fault.severity = g[0][3];
            m->u.fault.count = get16(g[0] + 4);
            m->u.fault.frame_id = get32(g[1]);
            m->u.fault.detail = get16(g[1] + 4);
            if (m->u.fault.active > 1 || m->u.fault.severity > 2) return PL_E_VALUE;
            break;
        case PL_MSG_COMMAND:
            m->u.command.command = g[0][0];
            m->u.command.arg = g[0][1];
            m->u.command.token = get16(g[0] + 2);
            m->u.command.survey_id = get16(g[0] + 4);
            break;
        case PL_MSG_ACK:
            m->u.ack.command = g[0][0];
            m->u.ack.result = g[0][1];
            m->u.ack.token = get16(g[0] + 2);
            if (m->u.ack.result > PL_ACK_REFUSED) return PL_E_VALUE;
            break;
        case PL_MSG_HEARTBEAT:
            m->u.heartbeat.uptime_ms = get32(g[0]);
            m->u.heartbeat.state = g[0][4];
            m->u.heartbeat.profile = g[0][5];
            m->u.heartbeat.frames_processed = get32(g[1]);
            m->u.heartbeat.active_fault = get16(g[1] + 4);
            m->u.heartbeat.frames_captured = get32(g[2]);
            m->u.heartbeat.frame_errors = get16(g[2] + 4);
            m->u.heartbeat.frames_dropped = get32(g[3]);
            m->u.heartbeat.fault_bits = get16(g[3] + 4);
            if (m->u.heartbeat.state > PL_STATE_FAULT) return PL_E_VALUE;
            break;
        case PL_MSG_FRAME:
            m->u.frame.frame_id = get32(g[0]);
            m->u.frame.status = g[0][4];
            m->u.frame.profile = g[0][5];
            m->u.frame.t_ms = get32(g[1]);
            m->u.frame.line_count = g[1][4];
            m->u.frame.fruit_count = g[1][5];
            m->u.frame.bunch_count = g[2][0];
            m->u.frame.latency_ms = g[2][1];
            m->u.frame.survey_id = get16(g[2] + 2);
            m->u.frame.bunch_index = g[2][4];
            if (m->u.frame.status > PL_FRAME_PARTIAL) return PL_E_VALUE;
            break;
        case PL_MSG_LINE:
            m->u.line.p0 = getVec(g[0]);
            m->u.line.p1 = getVec(g[1]);
            m->u.line.pick = getVec(g[2]);
            m->u.line.direction = getVec(g[3]);
            m->u.line.frame_id = get32(g[4]);
            m->u.line.index = g[4][4];
            m->u.line.ref = g[4][5];
            m->u.line.support = get16(g[5]);
            m->u.line.confidence = g[5][2];
            m->u.line.cluster = g[5][3];
            if (!refValid(m->u.line.ref)) return PL_E_VALUE;
            break;
        case PL_MSG_FRUIT:
            m->u.fruit.centre = getVec(g[0]);
            m->u.fruit.approach = getVec(g[1]);
            m->u.fruit.frame_id = get32(g[2]);
            m->u.fruit.index = g[2][4];
            m->u.fruit.ref = g[2][5];
            m->u.fruit.radius = get16(g[3]);
            m->u.fruit.branch = g[3][2];
            m->u.fruit.confidence = g[3][3];
            m->u.fruit.flags = g[3][4];
            if (!refValid(m->u.fruit.ref)) return PL_E_VALUE;
            break;
        case PL_MSG_BUNCH:
            m->u.bunch.box_min = getVec(g[0]);
            m->u.bunch.box_max = getVec(g[1]);
            m->u.bunch.approach = getVec(g[2]);
            m->u.bunch.frame_id = get32(g[3]);
            m->u.bunch.index = g[3][4];
            m->u.bunch.ref = g[3][5];
            m->u.bunch.approach_base = getVec(g[4]);
            m->u.bunch.obb_centre = getVec(g[5]);
            m->u.bunch.obb_half = getVec(g[6]);
            m->u.bunch.obb_axis0 = getVec(g[7]);
            m->u.bunch.obb_axis1 = getVec(g[8]);
            m->u.bunch.fruit_count = g[9][0];
            m->u.bunch.order = g[9][1];
            m->u.bunch.survey_id = get16(g[9] + 2);
            m->u.bunch.flags = g[9][4];
            if (!refValid(m->u.bunch.ref) || (m->u.bunch.ref & (uint8_t)~PL_FLAG_SATURATED) != PL_REF_CAMERA ||
                (m->u.bunch.flags & (uint8_t)~(PL_BUNCH_NO_BASE | PL_BUNCH_BASE_SATURATED)) != 0u ||
                m->u.bunch.obb_half.x < 0 || m->u.bunch.obb_half.y < 0 || m->u.bunch.obb_half.z < 0 ||
                !unitValid(m->u.bunch.obb_axis0) || !unitValid(m->u.bunch.obb_axis1)) {
                return PL_E_VALUE;
            }
            break;
        default:
            return PL_E_TYPE;
    }
    return PL_OK;
}

uint16_t pl_crc16(const uint8_t* data, size_t length) {
    uint32_t crc = 0xFFFFu; /* unsigned arithmetic throughout; kept to 16 bits */
    size_t i;
    int bit;
    for (i = 0; i < length; ++i) {
        crc ^= (uint32_t)data[i] << 8u;
        for (bit = 0; bit < 8; ++bit) {
            crc = (crc & 0x8000u) != 0u ? ((crc << 1u) ^ 0x1021u) : (crc << 1u);
            crc &= 0xFFFFu;
        }
    }
    return (uint16_t)crc;
}

/* ---- serial: COBS framing ---- */

int pl_serial_encode(const pl_message* msg, uint8_t seq, uint8_t* out, size_t capacity) {
    uint8_t raw[PL_SERIAL_MAX_RAW];
    int n = pl_encode_payload(msg, raw + 4, sizeof raw - 4);
    size_t rawLen, r, w, codeAt;
    uint8_t code;
    uint16_t crc;
    if (n < 0) return n;
    raw[0] = (uint8_t)PL_PROTOCOL_VERSION;
    raw[1] = msg->type;
    raw[2] = seq;
    raw[3] = (uint8_t)n;
    rawLen = 4u + (size_t)n;
    crc = pl_crc16(raw, rawLen);
    raw[rawLen++] = (uint8_t)(crc >> 8);
    raw[rawLen++] = (uint8_t)(crc & 0xFFu);
    /* COBS: each block starts with the distance to the next zero; raw is < 254 bytes. */
    if (capacity < rawLen + 2u) return PL_E_SPACE;
    codeAt = 0;
    w = 1;
    code = 1;
    for (r = 0; r < rawLen; ++r) {
        if (raw[r] == 0) {
            out[codeAt] = code;
            codeAt = w++;
            code = 1;
        } else {
            out[w++] = raw[r];
            ++code;
        }
    }
    out[codeAt] = code;
    out[w++] = 0;
    return (int)w;
}

void pl_serial_decoder_init(pl_serial_decoder* d) {
    size_t i;
    for (i = 0; i < sizeof d->buffer; ++i) d->buffer[i] = 0;
    d->length = 0;
    d->discarding = 0;
    d->frames_ok = 0;
    d->crc_errors = 0;
    d->framing_errors = 0;
    d->version_errors = 0;
    d->payload_errors = 0;
}

/* Decodes the COBS frame in d->buffer[0..length) (no delimiter) in place into raw. */
static int cobsDecode(const uint8_t* in, size_t length, uint8_t* raw, size_t capacity, size_t* rawLen) {
    size_t r = 0, w = 0, i;
    while (r < length) {
        const uint8_t code = in[r++];
        if (code == 0 || r + (size_t)(code - 1u) > length) return PL_E_FRAMING;
        for (i = 1; i < code; ++i) {
            if (w >= capacity) return PL_E_FRAMING;
            raw[w++] = in[r++];
        }
        if (code != 0xFFu && r < length) {
            if (w >= capacity) return PL_E_FRAMING;
            raw[w++] = 0;
        }
    }
    *rawLen = w;
    return PL_OK;
}

static int finishFrame(pl_serial_decoder* d, pl_message* out, uint8_t* seq) {
    uint8_t raw[PL_SERIAL_MAX_RAW];
    size_t rawLen = 0;
    uint16_t crc;
    int rc;
    if (cobsDecode(d->buffer, d->length, raw, sizeof raw, &rawLen) != PL_OK || rawLen < 6u) {
        ++d->framing_errors;
        return PL_E_FRAMING;
    }
    crc = (uint16_t)((raw[rawLen - 2u] << 8) | raw[rawLen - 1u]);
    if (pl_crc16(raw, rawLen - 2u) != crc) {
        ++d->crc_errors;
        return PL_E_CRC;
    }
    if (raw[0] != PL_PROTOCOL_VERSION) {
        ++d->version_errors;
        return PL_E_VERSION;
    }
    if ((size_t)raw[3] != rawLen - 6u) {
        ++d->framing_errors;
        return PL_E_LENGTH;
    }
    rc = pl_decode_payload(raw[1], raw + 4, raw[3], out);
    if (rc != PL_OK) {
        ++d->payload_errors;
        return rc;
    }
    *seq = raw[2];
    ++d->frames_ok;
    return 1;
}

int pl_serial_decoder_push(pl_serial_decoder* d, uint8_t byte, pl_message* out, uint8_t* seq) {
    if (byte == 0) {
        int rc;
        if (d->discarding) {
            d->discarding = 0;
            d->length = 0;
            return PL_E_FRAMING;
        }
        if (d->length == 0) return 0; /* idle delimiters are allowed */
        rc = finishFrame(d, out, seq);
        d->length = 0;
        return rc;
    }
    if (d->discarding) return 0;
    if (d->length >= sizeof d->buffer) {
        ++d->framing_errors;
        d->discarding = 1;
        d->length = 0;
        return 0;
    }
    d->buffer[d->length++] = byte;
    return 0;
}

/* ---- CAN ---- */

uint8_t pl_can_fd_length(size_t bytes) {
    static const uint8_t kLengths[] = {8, 12, 16, 20, 24, 32, 48, 64};
    size_t i;
    if (bytes <= 8u) return (uint8_t)bytes;
    for (i = 0; i < sizeof kLengths; ++i) {
        if (bytes <= kLengths[i]) return kLengths[i];
    }
    return 0;
}

int pl_can_encode(const pl_message* msg, uint8_t seq, uint32_t base_id, int fd,
                  pl_can_frame* frames, size_t capacity) {
    uint8_t payload[PL_MAX_PAYLOAD];
    const int n = pl_encode_payload(msg, payload, sizeof payload);
    size_t groups, g, i;
    if (n < 0) return n;
    groups = (size_t)n / PL_GROUP_BYTES;
    if (fd) {
        pl_can_frame* f = &frames[0];
        const size_t used = 2u + (size_t)n;
        if (capacity < 1u) return PL_E_SPACE;
        f->id = base_id + PL_CAN_FD_OFFSET + msg->type;
        f->fd = 1;
        f->length = pl_can_fd_length(used);
        f->data[0] = seq;
        f->data[1] = (uint8_t)groups;
        for (i = 0; i < (size_t)n; ++i) f->data[2u + i] = payload[i];
        for (i = used; i < sizeof f->data; ++i) f->data[i] = 0;
        return 1;
    }
    if (capacity < groups) return PL_E_SPACE;
    for (g = 0; g < groups; ++g) {
        pl_can_frame* f = &frames[g];
        f->id = base_id + msg->type;
        f->fd = 0;
        f->length = 8;
        f->data[0] = seq;
        f->data[1] = (uint8_t)((g << 4) | (groups - 1u));
        for (i = 0; i < PL_GROUP_BYTES; ++i) f->data[2u + i] = payload[g * PL_GROUP_BYTES + i];
        for (i = 8; i < sizeof f->data; ++i) f->data[i] = 0;
    }
    return (int)groups;
}

void pl_can_decoder_init(pl_can_decoder* d, uint32_t base_id) {
    size_t i;
    d->base_id = base_id;
    d->type = 0;
    d->seq = 0;
    d->count = 0;
    d->received = 0;
    for (i = 0; i < sizeof d->payload; ++i) d->payload[i] = 0;
    d->messages_ok = 0;
    d->sequence_errors = 0;
    d->payload_errors = 0;
    d->foreign_frames = 0;
}

static int deliver(pl_can_decoder* d, uint8_t type, const uint8_t* payload, size_t length,
                   pl_message* out) {
    const int rc = pl_decode_payload(type, payload, length, out);
    if (rc != PL_OK) {
        ++d->payload_errors;
        return rc;
    }
    ++d->messages_ok;
    return 1;
}

int pl_can_decoder_push(pl_can_decoder* d, const pl_can_frame* f, pl_message* out, uint8_t* seq) {
    uint32_t offset;
    uint8_t type, part, count;
    size_t i;
    if (f->id < d->base_id) {
        ++d->foreign_frames;
        return 0;
    }
    offset = f->id - d->base_id;
    if (f->fd) {
        size_t groups;
        if (offset < PL_CAN_FD_OFFSET || offset - PL_CAN_FD_OFFSET >= PL_MSG_TYPE_COUNT) {
            ++d->foreign_frames;
            return 0;
        }
        type = (uint8_t)(offset - PL_CAN_FD_OFFSET);
        groups = f->length >= 2u ? f->data[1] : 0u;
        if (f->length < 2u || f->length > 64u || groups != pl_message_groups(type) ||
            2u + groups * PL_GROUP_BYTES > f->length) {
            ++d->payload_errors;
            return PL_E_LENGTH;
        }
        *seq = f->data[0];
        return deliver(d, type, f->data + 2, groups * PL_GROUP_BYTES, out);
    }
    if (offset >= PL_MSG_TYPE_COUNT) {
        ++d->foreign_frames;
        return 0;
    }
    type = (uint8_t)offset;
    if (f->length != 8u) {
        ++d->payload_errors;
        return PL_E_LENGTH;
    }
    part = (uint8_t)(f->data[1] >> 4);
    count = (uint8_t)((f->data[1] & 0x0Fu) + 1u);
    if (count != pl_message_groups(type)) {
        ++d->payload_errors;
        return PL_E_LENGTH;
    }
    if (part == 0) {
        if (d->received != 0 && d->received != d->count) ++d->sequence_errors; /* abandoned */
        d->type = type;
        d->seq = f->data[0];
        d->count = count;
        d->received = 0;
    } else if (d->received != part || d->type != type || d->seq != f->data[0]) {
        ++d->sequence_errors;
        d->received = 0;
        return PL_E_SEQUENCE;
    }
    for (i = 0; i < PL_GROUP_BYTES; ++i) d->payload[part * PL_GROUP_BYTES + i] = f->data[2u + i];
    d->received = (uint8_t)(part + 1u);
    if (d->received < d->count) return 0;
    d->received = 0;
    *seq = d->seq;
    return deliver(d, type, d->payload, (size_t)count * PL_GROUP_BYTES, out);
}
