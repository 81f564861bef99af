#!/usr/bin/env python3
"""Writes firmware/protocol/pickline.dbc: the CAN view of the pickline wire protocol, version 3.

The layout is the one of firmware/protocol/pickline_protocol.h: a message is a payload of
6-byte groups. Classic CAN sends one group per frame, [seq, part << 4 | count - 1, group];
the DBC multiplexes the frame's signals on `part`. CAN FD sends [seq, count, groups...].
Usage: make_dbc.py [--base 0x300] [OUT]   (default OUT: firmware/protocol/pickline.dbc)
"""
import argparse
import pathlib
import sys

FD_OFFSET = 0x20

# (name, byte offset in the group, bits, signed, scale, unit)
def vec(prefix, scale, unit):
    return [(f"{prefix}_x", 0, 16, True, scale, unit), (f"{prefix}_y", 2, 16, True, scale, unit),
            (f"{prefix}_z", 4, 16, True, scale, unit)]

MESSAGES = [
    ("FAULT", 0x00, [
        [("code", 0, 16, False, 1, ""), ("active", 2, 8, False, 1, ""),
         ("severity", 3, 8, False, 1, ""), ("count", 4, 16, False, 1, "")],
        [("frame_id", 0, 32, False, 1, ""), ("detail", 4, 16, False, 1, "")]]),
    ("COMMAND", 0x01, [
        [("command", 0, 8, False, 1, ""), ("arg", 1, 8, False, 1, ""), ("token", 2, 16, False, 1, ""),
         ("survey_id", 4, 16, False, 1, "")]]),
    ("ACK", 0x02, [
        [("command", 0, 8, False, 1, ""), ("result", 1, 8, False, 1, ""), ("token", 2, 16, False, 1, "")]]),
    ("HEARTBEAT", 0x03, [
        [("uptime_ms", 0, 32, False, 1, "ms"), ("state", 4, 8, False, 1, ""), ("profile", 5, 8, False, 1, "")],
        [("frames_processed", 0, 32, False, 1, ""), ("active_fault", 4, 16, False, 1, "")],
        [("frames_captured", 0, 32, False, 1, ""), ("frame_errors", 4, 16, False, 1, "")],
        [("frames_dropped", 0, 32, False, 1, ""), ("fault_bits", 4, 16, False, 1, "")]]),
    ("FRAME", 0x04, [
        [("frame_id", 0, 32, False, 1, ""), ("status", 4, 8, False, 1, ""), ("profile", 5, 8, False, 1, "")],
        [("t_ms", 0, 32, False, 1, "ms"), ("line_count", 4, 8, False, 1, ""), ("fruit_count", 5, 8, False, 1, "")],
        [("bunch_count", 0, 8, False, 1, ""), ("latency_ms", 1, 8, False, 1, "ms"),
         ("survey_id", 2, 16, False, 1, ""), ("bunch_index", 4, 8, False, 1, "")]]),
    ("LINE", 0x05, [
        vec("p0", 0.1, "mm"), vec("p1", 0.1, "mm"), vec("pick", 0.1, "mm"), vec("dir", 0.0001, ""),
        [("frame_id", 0, 32, False, 1, ""), ("index", 4, 8, False, 1, ""), ("ref", 5, 8, False, 1, "")],
        [("support", 0, 16, False, 1, ""), ("confidence", 2, 8, False, 1 / 255, ""), ("cluster", 3, 8, False, 1, "")]]),
    ("FRUIT", 0x06, [
        vec("centre", 0.1, "mm"), vec("approach", 0.0001, ""),
        [("frame_id", 0, 32, False, 1, ""), ("index", 4, 8, False, 1, ""), ("ref", 5, 8, False, 1, "")],
        [("radius", 0, 16, False, 0.1, "mm"), ("branch", 2, 8, False, 1, ""),
         ("confidence", 3, 8, False, 1 / 255, ""), ("flags", 4, 8, False, 1, "")]]),
    ("BUNCH", 0x07, [
        vec("box_min", 0.1, "mm"), vec("box_max", 0.1, "mm"), vec("approach", 0.1, "mm"),
        [("frame_id", 0, 32, False, 1, ""), ("index", 4, 8, False, 1, ""), ("ref", 5, 8, False, 1, "")],
        vec("approach_base", 0.1, "mm"), vec("obb_centre", 0.1, "mm"), vec("obb_half", 0.1, "mm"),
        vec("obb_axis0", 0.0001, ""), vec("obb_axis1", 0.0001, ""),
        [("fruit_count", 0, 8, False, 1, ""), ("order", 1, 8, False, 1, ""), ("survey_id", 2, 16, False, 1, ""),
         ("flags", 4, 8, False, 1, "")]]),
]

# Signal comments: the frame of reference of what the controller moves the arm by.
COMMENTS = {
    "BUNCH": [
        ("box_min_x", "axis-aligned box corner, survey camera frame (x right, y down, z forward), 0.1 mm"),
        ("approach_x", "close-range viewpoint, survey camera frame, 0.1 mm"),
        ("approach_base_x", "close-range viewpoint, robot base frame ([hand_eye] transform), 0.1 mm; "
                            "zero with flags bit 0 (no hand-eye transform)"),
        ("obb_centre_x", "PCA-oriented box centre, survey camera frame, 0.1 mm"),
        ("obb_half_x", "PCA box half extents along axis0, axis1, axis0 x axis1; 0.1 mm, 0..3276.7 mm"),
        ("obb_axis0_x", "PCA box first axis (largest variance), unit vector in 1e-4, camera frame"),
        ("obb_axis1_x", "PCA box second axis, unit vector in 1e-4, camera frame; third = axis0 x axis1"),
        ("survey_id", "the SURVEY this list answers (1..65535, 0 none); (survey_id, index) names a bunch"),
        ("flags", "bit 0: no robot-frame approach; bit 1: robot-frame approach clipped"),
    ],
    "FRAME": [("survey_id", "the SURVEY this frame answers, or the survey of the bunch a CLOSE_SHOT "
                            "names (1..65535); 0 for any other frame"),
              ("bunch_index", "a close shot's frame (profile 5 stem_close, survey_id not 0): the bunch's "
                              "index in that survey; 0 otherwise")],
    "COMMAND": [("command", "pl_command_code: 1 trigger, 2 select_profile, 3 pause, 4 resume, "
                            "5 clear_faults, 6 ping, 7 survey, 8 close_shot"),
                ("arg", "select_profile: pl_profile; close_shot: the bunch's index in its survey; else 0"),
                ("survey_id", "close_shot: the survey the bunch belongs to (1..65535); 0 for every other command")],
}

SENDER = {"COMMAND": "Controller"}

# pl_fault_code in pickline_protocol.h
FAULT_CODES = [(0, "none"), (1, "camera_timeout"), (2, "camera_lost"), (3, "bad_frame"), (4, "pipeline"),
               (5, "capacity"), (6, "link_write"), (7, "link_bus_off"), (8, "config"), (9, "model"),
               (10, "frame_dropped"), (11, "bad_command"), (12, "link_peer_lost"), (13, "unknown_bunch"),
               (14, "request_timeout")]


def fmt(x):
    return repr(float(x)).rstrip("0").rstrip(".") if x != int(x) else str(int(x))


def signal(name, start_bit, bits, signed, scale, unit, mux=""):
    if signed:
        lo, hi = -(1 << (bits - 1)) * scale, ((1 << (bits - 1)) - 1) * scale
    else:
        lo, hi = 0, ((1 << bits) - 1) * scale
    sign = "-" if signed else "+"
    receiver = "Perception" if mux == "CMD" else "Controller"
    mux_text = f" {mux}" if mux and mux != "CMD" else ""
    return (f' SG_ {name}{mux_text} : {start_bit}|{bits}@1{sign} ({fmt(scale)},0) '
            f'[{fmt(round(lo, 6))}|{fmt(round(hi, 6))}] "{unit}" {receiver}')


def build(base):
    out = ['VERSION "pickline protocol 3"', "", "NS_ :", "", "BS_:", "", "BU_: Perception Controller", ""]
    fd_ids = []
    for name, offset, groups in MESSAGES:
        sender = SENDER.get(name, "Perception")
        cmd = "CMD" if sender == "Controller" else ""
        # classic: multiplexed on part
        out.append(f"BO_ {base + offset} {name}: 8 {sender}")
        out.append(signal("seq", 0, 8, False, 1, "", cmd))
        out.append(signal("count_m1", 8, 4, False, 1, "", cmd))
        if len(groups) > 1:
            out.append(signal("part", 12, 4, False, 1, "", "M"))
        else:
            out.append(signal("part", 12, 4, False, 1, "", cmd))
        for g, fields in enumerate(groups):
            for fname, byte, bits, signed, scale, unit in fields:
                mux = f"m{g}" if len(groups) > 1 else cmd
                out.append(signal(fname, 16 + 8 * byte, bits, signed, scale, unit, mux))
        out.append("")
        # FD: one frame
        payload = 2 + 6 * len(groups)
        dlc = next(n for n in (8, 12, 16, 20, 24, 32, 48, 64) if n >= payload)
        fd_id = base + FD_OFFSET + offset
        fd_ids.append(fd_id)
        out.append(f"BO_ {fd_id} {name}_FD: {dlc} {sender}")
        out.append(signal("seq", 0, 8, False, 1, "", cmd))
        out.append(signal("groups", 8, 8, False, 1, "", cmd))
        for g, fields in enumerate(groups):
            for fname, byte, bits, signed, scale, unit in fields:
                out.append(signal(fname, 16 + 8 * (6 * g + byte), bits, signed, scale, unit, cmd))
        out.append("")
    out.append('CM_ "pickline wire protocol version 3; see firmware/protocol/pickline_protocol.h";')
    for name, offset, _ in MESSAGES:
        for fd in (0, FD_OFFSET):
            for sig, text in COMMENTS.get(name, []):
                out.append(f'CM_ SG_ {base + fd + offset} {sig} "{text}";')
    out.append('BA_DEF_ BO_ "VFrameFormat" ENUM "StandardCAN","ExtendedCAN","reserved","J1939PG",'
               '"reserved","reserved","reserved","reserved","reserved","reserved","reserved",'
               '"reserved","reserved","reserved","StandardCAN_FD","ExtendedCAN_FD";')
    out.append('BA_DEF_DEF_ "VFrameFormat" "StandardCAN";')
    for fd_id in fd_ids:
        out.append(f'BA_ "VFrameFormat" BO_ {fd_id} 14;')
    # The fault codes (pl_fault_code), on FAULT's code and HEARTBEAT's active_fault, classic and FD.
    for offset, name in ((0x00, "code"), (0x03, "active_fault")):
        for fd in (0, FD_OFFSET):
            out.append(f"VAL_ {base + fd + offset} {name} " +
                       " ".join(f'{code} "{text}"' for code, text in FAULT_CODES) + " ;")
    return "\n".join(out) + "\n"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--base", type=lambda s: int(s, 0), default=0x300)
    parser.add_argument("out", nargs="?",
                        default=str(pathlib.Path(__file__).resolve().parents[2] / "firmware/protocol/pickline.dbc"))
    args = parser.parse_args()
    text = build(args.base)
    if args.out == "-":
        sys.stdout.write(text)
    else:
        pathlib.Path(args.out).write_text(text)


if __name__ == "__main__":
    main()
