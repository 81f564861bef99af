#!/usr/bin/env python3
"""Reads a candump log with python-can, decodes each pickline message with canmatrix against the
DBC, and checks every signal against the expected values; also that the DBC names every fault code
of pickline_protocol.h (beside the DBC) on FAULT and HEARTBEAT, classic and FD, as the header does.
Usage: check_can_log.py DBC LOG JSON"""
import json
import os
import re
import sys

import can
import canmatrix.formats


def check_fault_codes(db, dbc_path):
    header = open(os.path.join(os.path.dirname(dbc_path), "pickline_protocol.h")).read()
    enum = re.search(r"typedef enum \{([^}]*)\} pl_fault_code;", header).group(1)
    codes = {int(v): n.lower() for n, v in re.findall(r"PL_FAULT_(\w+) = (\d+)", enum)}
    if len(codes) < 13:
        sys.exit(f"pl_fault_code: only {len(codes)} codes parsed from the header")
    for frame_name, signal in (("FAULT", "code"), ("FAULT_FD", "code"), ("HEARTBEAT", "active_fault"),
                               ("HEARTBEAT_FD", "active_fault")):
        values = {int(k): v for k, v in db.frame_by_name(frame_name).signal_by_name(signal).values.items()}
        if values != codes:
            sys.exit(f"{frame_name}.{signal} value table {values} differs from pl_fault_code {codes}")
    print(f"{len(codes)} fault codes named alike in the DBC and the header")


def main():
    dbc_path, log_path, json_path = sys.argv[1:4]
    db = canmatrix.formats.loadp_flat(dbc_path)
    check_fault_codes(db, dbc_path)
    expected = json.load(open(json_path))
    frames = list(can.CanutilsLogReader(log_path))
    decoded = []
    pending = {}
    for msg in frames:
        frame = db.frame_by_id(canmatrix.ArbitrationId(msg.arbitration_id))
        if frame is None:
            sys.exit(f"unknown identifier {msg.arbitration_id:#x}")
        values = {name: sig.phys_value for name, sig in frame.decode(bytes(msg.data)).items()}
        if msg.is_fd:
            if not frame.name.endswith("_FD"):
                sys.exit(f"{frame.name}: FD frame on a classic identifier")
            decoded.append((frame.name[:-3], values))
            continue
        # classic: parts 0..count-1 share seq; merge their signals
        key = frame.name
        part = int(values.get("part", 0))
        count = int(values["count_m1"]) + 1
        acc = pending.setdefault(key, {})
        if part == 0:
            acc.clear()
            acc["_seq"] = values["seq"]
        elif acc.get("_seq") != values["seq"]:
            sys.exit(f"{key}: part {part} from another message")
        acc.update(values)
        if part == count - 1:
            decoded.append((key, {k: v for k, v in acc.items() if not k.startswith("_")}))
            acc.clear()
    if len(decoded) != len(expected):
        sys.exit(f"decoded {len(decoded)} messages, expected {len(expected)}")
    checked = 0
    for (name, values), want in zip(decoded, expected):
        if name != want["message"]:
            sys.exit(f"message {name}, expected {want['message']}")
        for signal, value in want["signals"].items():
            got = float(values[signal])
            if abs(got - float(value)) > 1e-6 + 1e-9 * abs(float(value)):
                sys.exit(f"{name}.{signal} = {got}, expected {value}")
            checked += 1
    print(f"{len(decoded)} messages, {checked} signals match the DBC decoding")
    print(f"{checked} passed, 0 failed")


if __name__ == "__main__":
    main()
