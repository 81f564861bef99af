/* A controller's view of the protocol, in C99: encode a command, decode pickline's line. */
#include <stdio.h>
#include <string.h>

#include "pickline_protocol.h"

static int failures = 0;
static int checks = 0;

static void check(int ok, const char* what) {
    ++checks;
    if (!ok) {
        ++failures;
        printf("FAILED: %s\n", what);
    }
}

int main(void) {
    pl_message cmd, line, bunch, back;
    uint8_t wire[PL_SERIAL_MAX_FRAME];
    pl_serial_decoder dec;
    pl_can_frame frames[PL_MAX_GROUPS];
    pl_can_decoder can;
    uint8_t seq = 0;
    int n, i, got = 0;

    memset(&cmd, 0, sizeof cmd);
    cmd.type = PL_MSG_COMMAND;
    cmd.u.command.command = PL_CMD_TRIGGER;
    cmd.u.command.token = 0xBEEF;
    n = pl_serial_encode(&cmd, 7, wire, sizeof wire);
    check(n > 0 && wire[n - 1] == 0, "command encodes to a COBS frame");
    pl_serial_decoder_init(&dec);
    for (i = 0; i < n; ++i) {
        if (pl_serial_decoder_push(&dec, wire[i], &back, &seq) == 1) got = 1;
    }
    check(got && seq == 7 && back.u.command.token == 0xBEEF, "command decodes");

    memset(&line, 0, sizeof line);
    line.type = PL_MSG_LINE;
    line.u.line.frame_id = 123456u;
    line.u.line.p0.x = -1200;
    line.u.line.p1.z = 9000;
    line.u.line.direction.y = -10000;
    line.u.line.confidence = 200;
    n = pl_can_encode(&line, 3, PL_CAN_DEFAULT_BASE_ID, 0, frames, PL_MAX_GROUPS);
    check(n == 6, "a line takes six classic CAN frames");
    pl_can_decoder_init(&can, PL_CAN_DEFAULT_BASE_ID);
    got = 0;
    for (i = 0; i < n; ++i) {
        if (pl_can_decoder_push(&can, &frames[i], &back, &seq) == 1) got = 1;
    }
    check(got && back.u.line.frame_id == 123456u && back.u.line.p0.x == -1200 &&
              back.u.line.direction.y == -10000 && back.u.line.confidence == 200,
          "line reassembles from classic CAN");
    n = pl_can_encode(&line, 4, PL_CAN_DEFAULT_BASE_ID, 1, frames, PL_MAX_GROUPS);
    check(n == 1 && frames[0].length == 48, "a line fits one CAN FD frame of 48 bytes");

    memset(&bunch, 0, sizeof bunch);
    bunch.type = PL_MSG_BUNCH;
    bunch.u.bunch.frame_id = 99u;
    bunch.u.bunch.survey_id = 4321u;
    bunch.u.bunch.index = 3;
    bunch.u.bunch.approach_base.z = -4500;
    bunch.u.bunch.obb_half.x = 600;
    bunch.u.bunch.obb_axis0.x = 10000;
    bunch.u.bunch.obb_axis1.y = -10000;
    bunch.u.bunch.fruit_count = 9;
    n = pl_can_encode(&bunch, 5, PL_CAN_DEFAULT_BASE_ID, 0, frames, PL_MAX_GROUPS);
    check(n == 10, "a bunch takes ten classic CAN frames");
    got = 0;
    for (i = 0; i < n; ++i) {
        if (pl_can_decoder_push(&can, &frames[i], &back, &seq) == 1) got = 1;
    }
    check(got && back.type == PL_MSG_BUNCH && back.u.bunch.survey_id == 4321u && back.u.bunch.index == 3 &&
              back.u.bunch.approach_base.z == -4500 && back.u.bunch.obb_half.x == 600 &&
              back.u.bunch.obb_axis1.y == -10000 && back.u.bunch.fruit_count == 9,
          "bunch reassembles from classic CAN");
    n = pl_can_encode(&bunch, 6, PL_CAN_DEFAULT_BASE_ID, 1, frames, PL_MAX_GROUPS);
    check(n == 1 && frames[0].length == 64, "a bunch fits one CAN FD frame of 64 bytes");
    got = 0;
    if (pl_can_decoder_push(&can, &frames[0], &back, &seq) == 1) got = 1;
    check(got && seq == 6 && back.u.bunch.obb_axis0.x == 10000, "bunch decodes from CAN FD");
    cmd.u.command.command = PL_CMD_SURVEY;
    check(pl_command_check(&cmd.u.command) == PL_ACK_OK, "survey is a command of this version");
    cmd.u.command.command = PL_CMD_CLOSE_SHOT;
    cmd.u.command.arg = 4;
    cmd.u.command.survey_id = 321u;
    check(pl_command_check(&cmd.u.command) == PL_ACK_OK, "close shot of bunch 4 of survey 321");
    n = pl_can_encode(&cmd, 7, PL_CAN_DEFAULT_BASE_ID, 0, frames, PL_MAX_GROUPS);
    got = 0;
    if (n == 1 && pl_can_decoder_push(&can, &frames[0], &back, &seq) == 1) got = 1;
    check(got && back.u.command.survey_id == 321u && back.u.command.arg == 4, "close shot round trip on CAN");
    cmd.u.command.survey_id = 0u;
    check(pl_command_check(&cmd.u.command) == PL_ACK_BAD_ARGUMENT, "a close shot names its survey");

    printf("%d passed, %d failed\n", checks - failures, failures);
    return failures == 0 ? 0 : 1;
}
