#!/usr/bin/env python3
"""tools/scenegen/join_replay.py: frames renumbered, files and truth carried over, mismatches refused."""
import json
import os
import subprocess
import sys
import tempfile

root = sys.argv[1]
tool = os.path.join(root, "tools", "scenegen", "join_replay.py")
guava = os.path.join(root, "scenes", "guava-d435i")
citrus = os.path.join(root, "scenes", "citrus-d435i")


def run(*args):
    return subprocess.run([sys.executable, tool] + list(args), capture_output=True, text=True)


def check(cond, what):
    if not cond:
        print("FAILED: " + what)
        sys.exit(1)


with tempfile.TemporaryDirectory() as tmp:
    out = os.path.join(tmp, "joined")
    r = run(out, guava, guava)
    check(r.returncode == 0, "join of two guava folders: " + r.stderr)
    src = json.load(open(os.path.join(guava, "manifest.json")))
    got = json.load(open(os.path.join(out, "manifest.json")))
    n = len(src["frames"])
    check(len(got["frames"]) == 2 * n, "frame count %d, expected %d" % (len(got["frames"]), 2 * n))
    for key in ("crop", "sensor", "view", "calibration", "format", "version"):
        check(got[key] == src[key], "manifest key " + key)
    for i, entry in enumerate(got["frames"]):
        check(entry["index"] == i and entry["t_us"] == i * 33333, "index and t_us of frame %d" % i)
        original = src["frames"][i % n]
        for key in ("colour", "depth", "labels", "instances"):
            if key in original:
                a = open(os.path.join(guava, original[key]), "rb").read()
                b = open(os.path.join(out, entry[key]), "rb").read()
                check(a == b and entry[key].startswith("frames/%06d." % i), "frame %d %s" % (i, key))
        truth = json.load(open(os.path.join(out, entry["truth"])))
        before = json.load(open(os.path.join(guava, original["truth"])))
        check(truth["frame"] == i, "truth frame number of frame %d" % i)
        check(truth["objects"] == before["objects"], "truth objects of frame %d" % i)
    check(open(os.path.join(out, got["calibration"]), "rb").read()
          == open(os.path.join(guava, src["calibration"]), "rb").read(), "calibration")

    r = run(out, guava)
    check(r.returncode == 2 and "not empty" in r.stderr, "a non-empty output folder is refused")
    r = run(os.path.join(tmp, "mixed"), guava, citrus)
    check(r.returncode == 2 and "crop" in r.stderr, "folders of two crops are refused")
    r = run(os.path.join(tmp, "missing"), os.path.join(tmp, "nowhere"))
    check(r.returncode == 2 and "manifest" in r.stderr, "a folder without a manifest is refused")
print("join_replay: all checks passed")
