/* Fuzz target: the C99 protocol decoder as the end-effector controller runs it (compiled as C99,
 * like the controller's own firmware). The first input byte picks the path:
 *   0: one payload of the type in byte 1 (pl_decode_payload);
 *   1: a serial byte stream (pl_serial_decoder_push);
 *   2: CAN frames, each [flags: bit 0 FD, id low, id high, length, data...] (pl_can_decoder_push).
 * Properties beyond "no crash": a payload that decodes re-encodes to a fixed point; every decoded
 * message re-encodes and decodes back to the same fields; the decoders' counters add up. */
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "firmware/protocol/pickline_protocol.h"

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

static void check(int ok, const char* what) {
    if (!ok) {
        fprintf(stderr, "protocol_decoder: %s\n", what);
        abort();
    }
}

/* Encoded bytes of a message (the payload only): a message is compared by its encoding, which
 * holds every field. */
static int payloadOf(const pl_message* m, uint8_t* out) {
    return pl_encode_payload(m, out, PL_MAX_PAYLOAD);
}

static void roundTrip(const pl_message* m, uint8_t seq) {
    uint8_t first[PL_MAX_PAYLOAD], second[PL_MAX_PAYLOAD];
    uint8_t frame[PL_SERIAL_MAX_FRAME];
    pl_can_frame can[PL_MAX_GROUPS];
    pl_serial_decoder sd;
    pl_can_decoder cd;
    pl_message back;
    uint8_t backSeq = 0;
    int n, i, rc = 0, fd;
    memset(first, 0, sizeof first);
    memset(second, 0, sizeof second);
    n = payloadOf(m, first);
    check(n > 0 && (size_t)n == pl_message_groups(m->type) * PL_GROUP_BYTES, "decoded message does not encode");
    /* serial */
    n = pl_serial_encode(m, seq, frame, sizeof frame);
    check(n > 0 && (size_t)n <= PL_SERIAL_MAX_FRAME, "serial encode failed");
    pl_serial_decoder_init(&sd);
    for (i = 0; i < n; ++i) rc = pl_serial_decoder_push(&sd, frame[i], &back, &backSeq);
    check(rc == 1 && backSeq == seq && sd.frames_ok == 1u, "serial round trip failed");
    check(payloadOf(&back, second) > 0 && memcmp(first, second, sizeof first) == 0, "serial round trip changed fields");
    /* CAN, classic then FD */
    for (fd = 0; fd < 2; ++fd) {
        const int frames = pl_can_encode(m, seq, PL_CAN_DEFAULT_BASE_ID, fd, can, PL_MAX_GROUPS);
        check(frames > 0, "CAN encode failed");
        pl_can_decoder_init(&cd, PL_CAN_DEFAULT_BASE_ID);
        for (i = 0; i < frames; ++i) {
            rc = pl_can_decoder_push(&cd, &can[i], &back, &backSeq);
            check(i + 1 == frames ? rc == 1 : rc == 0, "CAN round trip failed");
        }
        check(backSeq == seq && payloadOf(&back, second) > 0 && memcmp(first, second, sizeof first) == 0,
              "CAN round trip changed fields");
    }
}

static void payloads(const uint8_t* data, size_t size) {
    pl_message m, again;
    uint8_t first[PL_MAX_PAYLOAD], second[PL_MAX_PAYLOAD];
    int n;
    if (size < 1) return;
    memset(&m, 0, sizeof m);
    if (pl_decode_payload(data[0], data + 1, size - 1, &m) != PL_OK) return;
    check(m.type == data[0], "decoded type differs");
    /* The re-encoded payload has the input's length and is a fixed point: it decodes to a
     * message that encodes to the same bytes. (Bytes a type does not use are written as zero.) */
    memset(first, 0, sizeof first);
    memset(second, 0, sizeof second);
    n = payloadOf(&m, first);
    check(n >= 0 && (size_t)n == size - 1, "a payload that decodes does not re-encode to its length");
    memset(&again, 0, sizeof again);
    check(pl_decode_payload(m.type, first, (size_t)n, &again) == PL_OK, "a re-encoded payload does not decode");
    check(payloadOf(&again, second) == n && memcmp(first, second, sizeof first) == 0,
          "decode and encode do not reach a fixed point");
    roundTrip(&m, 0x5A);
}

static void serial(const uint8_t* data, size_t size) {
    pl_serial_decoder d;
    uint32_t ok = 0, broken = 0;
    size_t i;
    pl_serial_decoder_init(&d);
    for (i = 0; i < size; ++i) {
        pl_message m;
        uint8_t seq = 0;
        const int rc = pl_serial_decoder_push(&d, data[i], &m, &seq);
        check(d.length <= sizeof d.buffer, "serial decoder buffer overrun");
        if (rc == 1) {
            ++ok;
            roundTrip(&m, seq);
        } else if (rc < 0) {
            ++broken;
        } else {
            check(rc == 0, "serial decoder returned an unknown result");
        }
    }
    check(d.frames_ok == ok, "frames_ok does not count the messages");
    /* Every broken frame is counted once; an overlong one when it starts, so one still being
     * discarded at the end of the input is counted without its result yet. */
    check(d.crc_errors + d.version_errors + d.payload_errors + d.framing_errors ==
              broken + (d.discarding ? 1u : 0u),
          "serial error counters do not add up");
}

static void can(const uint8_t* data, size_t size) {
    pl_can_decoder d;
    size_t p = 0;
    uint32_t ok = 0;
    pl_can_decoder_init(&d, PL_CAN_DEFAULT_BASE_ID);
    while (p + 4 <= size) {
        pl_can_frame f;
        pl_message m;
        uint8_t seq = 0;
        int rc;
        size_t n;
        memset(&f, 0, sizeof f);
        f.fd = (uint8_t)(data[p] & 1u);
        f.id = (uint32_t)(data[p + 1] | ((data[p + 2] & 0x07u) << 8));
        f.length = data[p + 3];
        if (f.length > 64u) f.length = 64u; /* the driver never gives more */
        p += 4;
        n = size - p < f.length ? size - p : f.length;
        memcpy(f.data, data + p, n);
        p += n;
        rc = pl_can_decoder_push(&d, &f, &m, &seq);
        check(d.received < PL_MAX_GROUPS && d.received <= d.count, "CAN reassembly state out of range");
        if (rc == 1) {
            ++ok;
            roundTrip(&m, seq);
        } else {
            check(rc <= 0, "CAN decoder returned an unknown result");
        }
    }
    check(d.messages_ok == ok, "messages_ok does not count the messages");
}

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    if (size < 1) return 0;
    switch (data[0] % 3u) {
        case 0: payloads(data + 1, size - 1); break;
        case 1: serial(data + 1, size - 1); break;
        default: can(data + 1, size - 1); break;
    }
    return 0;
}
