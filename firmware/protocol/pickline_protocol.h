/*
 * pickline wire protocol, version 3: what the perception unit and the end-effector controller
 * say to each other over CAN (classic or FD) or a serial line.
 *
 * Dependency-free C99 (stdint.h, stddef.h only): an STM32-class controller compiles this header
 * and pickline_protocol.c as they are. No heap, no stdio, no floating point.
 *
 * Every message is a payload of 6-byte groups, little-endian, fields never straddling a group:
 *   - serial: COBS( version, type, seq, length, payload..., crc16_hi, crc16_lo ) then 0x00;
 *             CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF) over version..payload.
 *   - classic CAN: one frame per group, DLC 8: [seq, part << 4 | (count - 1), group bytes 0..5];
 *             frames of one message share seq; identifier = base + message offset.
 *   - CAN FD: one frame: [seq, count, groups...], DLC rounded up to a valid FD length (zero
 *             padding); identifier = base + PL_CAN_FD_OFFSET + message offset.
 * firmware/protocol/pickline.dbc describes the same layout for CAN tools.
 *
 * Units: positions in 0.1 mm (int16, +-3276.7 mm; a value outside is saturated and flagged),
 * unit vectors in 1e-4 (int16), radii in 0.1 mm (uint16), times in ms, confidence 0..255 = 0..1.
 * Frames of reference: PL_REF_CAMERA (depth camera frame: x right, y down, z forward) or
 * PL_REF_BASE (robot base frame, through the configured hand-eye transform).
 *
 * Version 2 (from 1): the SURVEY command, FRAME's survey_id, and BUNCH grown from 5 to 10 groups
 * (survey id, robot-frame approach, PCA-oriented box). A version-1 peer refuses version-2 serial
 * frames (PL_E_VERSION) and a 10-group BUNCH on CAN (PL_E_LENGTH).
 * Version 3 (from 2): the CLOSE_SHOT command, COMMAND's survey_id (bytes 4-5, zero for every
 * other command), FRAME's bunch_index, and the faults UNKNOWN_BUNCH and REQUEST_TIMEOUT. A
 * version-2 peer refuses version-3 serial frames (PL_E_VERSION) and, on CAN, a COMMAND or FRAME
 * whose new bytes are not zero (PL_E_VALUE: reserved bytes must be zero).
 */
#ifndef PICKLINE_PROTOCOL_H
#define PICKLINE_PROTOCOL_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define PL_PROTOCOL_VERSION 3u
#define PL_GROUP_BYTES 6u
#define PL_MAX_GROUPS 10u  /* CAN FD: 2 + 10 * 6 = 62 bytes in a 64-byte frame */
#define PL_MAX_PAYLOAD (PL_GROUP_BYTES * PL_MAX_GROUPS)
/* version, type, seq, length, payload, crc(2); COBS adds at most 1 byte per 254, then 0x00. */
#define PL_SERIAL_MAX_RAW (4u + PL_MAX_PAYLOAD + 2u)
#define PL_SERIAL_MAX_FRAME (PL_SERIAL_MAX_RAW + 2u + 1u)
#define PL_CAN_FD_OFFSET 0x20u
#define PL_CAN_DEFAULT_BASE_ID 0x300u

typedef enum {
    PL_MSG_FAULT = 0x00,      /* pickline -> controller, offset 0: highest CAN priority */
    PL_MSG_COMMAND = 0x01,    /* controller -> pickline */
    PL_MSG_ACK = 0x02,        /* pickline -> controller: answer to a command */
    PL_MSG_HEARTBEAT = 0x03,  /* pickline -> controller, periodic (link.heartbeat_ms) */
    PL_MSG_FRAME = 0x04,      /* pickline -> controller: one per processed frame, before its targets */
    PL_MSG_LINE = 0x05,       /* picking line */
    PL_MSG_FRUIT = 0x06,      /* fruit pose */
    PL_MSG_BUNCH = 0x07,      /* fruit bunch (far survey) */
    PL_MSG_TYPE_COUNT = 0x08
} pl_msg_type;

typedef enum { PL_REF_CAMERA = 0, PL_REF_BASE = 1 } pl_ref;

typedef enum {
    PL_STATE_STARTING = 0,
    PL_STATE_RUNNING = 1,
    PL_STATE_PAUSED = 2,
    PL_STATE_FAULT = 3
} pl_state;

typedef enum {
    PL_FRAME_OK = 0,
    PL_FRAME_ERROR = 1,       /* the frame failed; the fault message says why */
    PL_FRAME_PARTIAL = 2      /* some targets were dropped (a capacity was reached) */
} pl_frame_status;

typedef enum {
    PL_CMD_TRIGGER = 1,        /* process the next frame (triggered mode) */
    PL_CMD_SELECT_PROFILE = 2, /* arg: profile id (pl_profile) */
    PL_CMD_PAUSE = 3,
    PL_CMD_RESUME = 4,
    PL_CMD_CLEAR_FAULTS = 5,
    PL_CMD_PING = 6,
    PL_CMD_SURVEY = 7,         /* select bunch_survey, process the next frame, send its bunches */
    PL_CMD_CLOSE_SHOT = 8      /* arg: bunch index, survey_id: its survey; select stem_close,
                                  process the next frame, send its point + line */
} pl_command_code;

typedef enum {
    PL_ACK_OK = 0,
    PL_ACK_UNKNOWN_COMMAND = 1,
    PL_ACK_BAD_ARGUMENT = 2,
    PL_ACK_BUSY = 3,
    PL_ACK_REFUSED = 4
} pl_ack_result;

typedef enum {
    PL_PROFILE_NONE = 0,
    PL_PROFILE_LITCHI_BRANCH = 1,
    PL_PROFILE_GUAVA_POSE = 2,
    PL_PROFILE_CITRUS_FRUIT = 3,
    PL_PROFILE_BUNCH_SURVEY = 4,
    PL_PROFILE_STEM_CLOSE = 5,
    PL_PROFILE_INSPECT = 6
} pl_profile;

/* Fault codes; the DBC names them too. */
typedef enum {
    PL_FAULT_NONE = 0,
    PL_FAULT_CAMERA_TIMEOUT = 1,
    PL_FAULT_CAMERA_LOST = 2,
    PL_FAULT_BAD_FRAME = 3,
    PL_FAULT_PIPELINE = 4,
    PL_FAULT_CAPACITY = 5,
    PL_FAULT_LINK_WRITE = 6,
    PL_FAULT_LINK_BUS_OFF = 7,
    PL_FAULT_CONFIG = 8,
    PL_FAULT_MODEL = 9,
    PL_FAULT_FRAME_DROPPED = 10,
    PL_FAULT_BAD_COMMAND = 11,
    PL_FAULT_LINK_PEER_LOST = 12, /* the serial peer hung up (or its device vanished) */
    PL_FAULT_UNKNOWN_BUNCH = 13,  /* CLOSE_SHOT named a bunch the last survey did not send */
    PL_FAULT_REQUEST_TIMEOUT = 14 /* a SURVEY or CLOSE_SHOT got no frame in link.request_timeout_ms */
} pl_fault_code;

typedef struct { int16_t x, y, z; } pl_vec3;  /* 0.1 mm, or 1e-4 for unit vectors */

#define PL_FLAG_SATURATED 0x80u   /* a coordinate did not fit and was clipped */
#define PL_FRUIT_NO_BRANCH 0x01u  /* no mother branch: approach is the viewing ray */
#define PL_NO_BRANCH_ID 0xFFu

typedef struct {
    uint16_t code;        /* pl_fault_code */
    uint8_t active;       /* 1 raised, 0 cleared */
    uint8_t severity;     /* 0 info, 1 warning, 2 error */
    uint16_t count;       /* times raised since start (saturates) */
    uint32_t frame_id;
    uint16_t detail;      /* code-specific: errno, stage index, ... */
} pl_fault;

typedef struct {
    uint8_t command;      /* pl_command_code */
    uint8_t arg;
    uint16_t token;       /* echoed in the ack */
    uint16_t survey_id;   /* CLOSE_SHOT: the survey whose bunch `arg` is (1..65535); 0 otherwise */
} pl_command;

typedef struct {
    uint8_t command;
    uint8_t result;       /* pl_ack_result */
    uint16_t token;
} pl_ack;

typedef struct {
    uint32_t uptime_ms;
    uint8_t state;        /* pl_state */
    uint8_t profile;      /* pl_profile */
    uint32_t frames_processed;
    uint16_t active_fault; /* the most severe active pl_fault_code, 0 none */
    uint32_t frames_captured;
    uint16_t frame_errors;   /* frames that failed (saturates) */
    uint32_t frames_dropped; /* frames lost because the ring was full */
    uint16_t fault_bits;     /* bit c set while fault code c is active (PL_FAULT_BIT) */
} pl_heartbeat;

/* The fault_bits bit of a fault code, as an unsigned int (codes 1..15). */
#define PL_FAULT_BIT(code) (1u << (code))

typedef struct {
    uint32_t frame_id;
    uint8_t status;       /* pl_frame_status */
    uint8_t profile;
    uint32_t t_ms;        /* capture time, ms since start */
    uint8_t line_count;   /* messages that follow for this frame, per frame of reference */
    uint8_t fruit_count;
    uint8_t bunch_count;  /* packed with line/fruit counts in group 1 */
    uint8_t latency_ms;   /* capture to send, saturating at 255 */
    uint16_t survey_id;   /* the SURVEY this frame answers, or the survey of the bunch a
                             CLOSE_SHOT names (1..65535); 0 for any other frame */
    uint8_t bunch_index;  /* a close shot's frame (profile stem_close, survey_id not 0): the
                             bunch's index in that survey; 0 for any other frame */
} pl_frame;

typedef struct {
    uint32_t frame_id;
    uint8_t index;
    uint8_t ref;          /* pl_ref, | PL_FLAG_SATURATED */
    pl_vec3 p0;           /* 0.1 mm: the lower end */
    pl_vec3 p1;           /* 0.1 mm: the upper end */
    pl_vec3 pick;         /* 0.1 mm: picking point */
    pl_vec3 direction;    /* 1e-4: unit vector p0 -> p1 */
    uint16_t support;     /* points behind the line */
    uint8_t confidence;   /* 0..255 */
    uint8_t cluster;
} pl_line;

typedef struct {
    uint32_t frame_id;
    uint8_t index;
    uint8_t ref;
    pl_vec3 centre;       /* 0.1 mm */
    pl_vec3 approach;     /* 1e-4: from the mother branch to the centre */
    uint16_t radius;      /* 0.1 mm */
    uint8_t branch;       /* PL_NO_BRANCH_ID: none */
    uint8_t confidence;
    uint8_t flags;        /* PL_FRUIT_* */
} pl_fruit;

#define PL_BUNCH_NO_BASE 0x01u   /* no [hand_eye] transform: approach_base is zero, not a point */
#define PL_BUNCH_BASE_SATURATED 0x02u  /* approach_base did not fit and was clipped */

/* One bunch of a survey. `ref` is PL_REF_CAMERA (| PL_FLAG_SATURATED) and names the frame of
 * box_min, box_max, approach and the oriented box: the survey camera's. approach_base is the same
 * viewpoint in the robot base frame (the [hand_eye] transform), for the arm to move to. The
 * oriented box is the PCA box: obb_centre, half extents along axis0 (largest variance) and axis1;
 * the third axis is axis0 x axis1, and its half extent obb_half.z. */
typedef struct {
    uint32_t frame_id;
    uint8_t index;        /* 0.. in picking order: what a later close-shot request names */
    uint8_t ref;
    pl_vec3 box_min;      /* 0.1 mm: axis-aligned box */
    pl_vec3 box_max;
    pl_vec3 approach;     /* 0.1 mm: close-range viewpoint, camera frame */
    uint8_t fruit_count;
    uint8_t order;        /* picking order, 0 first */
    uint16_t survey_id;   /* as FRAME's: (survey_id, index) names this bunch */
    uint8_t flags;        /* PL_BUNCH_* */
    pl_vec3 approach_base; /* 0.1 mm: close-range viewpoint, robot base frame */
    pl_vec3 obb_centre;   /* 0.1 mm */
    pl_vec3 obb_half;     /* 0.1 mm, each 0..32767 (3276.7 mm) along axis0, axis1, axis0 x axis1 */
    pl_vec3 obb_axis0;    /* 1e-4: unit vector */
    pl_vec3 obb_axis1;    /* 1e-4: unit vector, orthogonal to axis0 */
} pl_bunch;

typedef struct {
    uint8_t type;         /* pl_msg_type */
    union {
        pl_fault fault;
        pl_command command;
        pl_ack ack;
        pl_heartbeat heartbeat;
        pl_frame frame;
        pl_line line;
        pl_fruit fruit;
        pl_bunch bunch;
    } u;
} pl_message;

typedef enum {
    PL_OK = 0,
    PL_E_TYPE = -1,       /* unknown message type */
    PL_E_LENGTH = -2,     /* payload length wrong for its type */
    PL_E_VALUE = -3,      /* a field out of its range */
    PL_E_SPACE = -4,      /* output buffer too small */
    PL_E_CRC = -5,
    PL_E_VERSION = -6,    /* a protocol version this side does not speak */
    PL_E_FRAMING = -7,    /* COBS or CAN segmentation broken */
    PL_E_SEQUENCE = -8    /* CAN parts out of order or from two messages */
} pl_result;

/* Groups a message type occupies (0 for an unknown type). */
size_t pl_message_groups(uint8_t type);

/* Payload bytes a message type uses (0 for an unknown type); the bytes after them, to the end of
 * its last group, are reserved: encoders write zero and decoders refuse anything else. */
size_t pl_message_used_bytes(uint8_t type);

/* Checks a decoded command against the commands of this protocol version. PL_ACK_OK, or
 * PL_ACK_UNKNOWN_COMMAND for a code it does not define, or PL_ACK_BAD_ARGUMENT for an argument
 * outside its range: SELECT_PROFILE takes a pl_profile from LITCHI_BRANCH to INSPECT, every
 * other command (SURVEY included) takes 0. Commands carry only these integers: no length, index, address or path
 * that a receiver could be made to follow. */
pl_ack_result pl_command_check(const pl_command* command);

/* Payload <-> message. Encode returns bytes written (groups * 6) or a negative pl_result.
 * Decode refuses a wrong length (PL_E_LENGTH), a nonzero reserved byte or a field out of its
 * range (PL_E_VALUE); it does not judge command codes (pl_command_check does, so that the
 * receiver can answer a well-formed but unknown command with its token). */
int pl_encode_payload(const pl_message* msg, uint8_t* out, size_t capacity);
int pl_decode_payload(uint8_t type, const uint8_t* in, size_t length, pl_message* out);

uint16_t pl_crc16(const uint8_t* data, size_t length);

/* ---- serial ---- */

/* One COBS frame ending in 0x00; returns its length or a negative pl_result. */
int pl_serial_encode(const pl_message* msg, uint8_t seq, uint8_t* out, size_t capacity);

typedef struct {
    uint8_t buffer[PL_SERIAL_MAX_FRAME];
    size_t length;
    uint8_t discarding;    /* an overlong frame is skipped to the next 0x00 */
    uint32_t frames_ok;
    uint32_t crc_errors;
    uint32_t framing_errors;   /* COBS errors, overlong frames, bad lengths */
    uint32_t version_errors;
    uint32_t payload_errors;   /* unknown types, bad field values */
} pl_serial_decoder;

void pl_serial_decoder_init(pl_serial_decoder* d);
/* Feeds one byte. Returns 1 when a message was completed into *out (and *seq), 0 when more
 * bytes are needed, or a negative pl_result when a frame ended broken (counted; decoding goes on
 * with the next frame: the 0x00 delimiter resynchronises). */
int pl_serial_decoder_push(pl_serial_decoder* d, uint8_t byte, pl_message* out, uint8_t* seq);

/* ---- CAN ---- */

typedef struct {
    uint32_t id;          /* 11-bit identifier */
    uint8_t fd;           /* 1: CAN FD frame */
    uint8_t length;       /* data bytes: 8 for classic; a valid FD length for FD */
    uint8_t data[64];
} pl_can_frame;

/* CAN FD data lengths are 0-8, 12, 16, 20, 24, 32, 48, 64. */
uint8_t pl_can_fd_length(size_t bytes);

/* Encodes into frames[0..n). Returns n, or a negative pl_result. */
int pl_can_encode(const pl_message* msg, uint8_t seq, uint32_t base_id, int fd,
                  pl_can_frame* frames, size_t capacity);

typedef struct {
    uint32_t base_id;
    uint8_t type;         /* message being reassembled */
    uint8_t seq;
    uint8_t count;
    uint8_t received;     /* parts received so far, in order */
    uint8_t payload[PL_MAX_PAYLOAD];
    uint32_t messages_ok;
    uint32_t sequence_errors;
    uint32_t payload_errors;
    uint32_t foreign_frames;   /* identifiers outside pickline's range: ignored */
} pl_can_decoder;

void pl_can_decoder_init(pl_can_decoder* d, uint32_t base_id);
/* Feeds one received frame. Returns 1 when a message is complete in *out (and *seq), 0 when more
 * parts are needed or the frame is not pickline's, or a negative pl_result (counted). */
int pl_can_decoder_push(pl_can_decoder* d, const pl_can_frame* frame, pl_message* out,
                        uint8_t* seq);

#ifdef __cplusplus
}
#endif

#endif /* PICKLINE_PROTOCOL_H */
