#!/usr/bin/env python3
"""Joins replay folders (REPLAY-FORMAT.md) of one crop and sensor into one folder.

    join_replay.py OUT IN [IN ...]

The frames of each input, in order, become frames 0..N-1 of OUT: every file a frame names is
hard-linked (copied where a link is not possible) under frames/NNNNNN.<suffix>, the truth file
rewritten with its new "frame" number, the timestamps made one 30 fps sequence. The inputs must
share crop, sensor and calibration (byte-identical calibration files), since one replay folder
has one camera; the manifest's generator names the inputs. Used to score several generated seeds
as one run of the evaluator (medians and matching over all frames at once).
"""
import json
import os
import re
import shutil
import sys

FRAME_FILES = ("colour", "depth", "labels", "instances", "truth")
FRAME_PERIOD_US = 33333


def fail(message):
    print("join_replay: " + message, file=sys.stderr)
    sys.exit(2)


def place(src, dst):
    try:
        os.link(src, dst)
    except OSError:
        shutil.copyfile(src, dst)


def renumber_truth(text, index, path):
    head = re.compile(r'^\s*\{\s*"frame"\s*:\s*\d+')
    if not head.match(text):
        fail(path + ': does not begin with {"frame": N')
    return head.sub('{"frame": %d' % index, text, count=1)


def main(argv):
    if len(argv) < 3:
        fail("usage: join_replay.py OUT IN [IN ...]")
    out, inputs = argv[1], argv[2:]
    if os.path.exists(out) and os.listdir(out):
        fail(out + " exists and is not empty")
    first = None
    calibration = None
    frames = []
    sources = []
    for folder in inputs:
        try:
            with open(os.path.join(folder, "manifest.json")) as f:
                manifest = json.load(f)
        except (OSError, ValueError) as e:
            fail("%s: cannot read manifest.json (%s)" % (folder, e))
        sources.append("%s (%s)" % (os.path.basename(os.path.normpath(folder)), manifest.get("generator", "?")))
        with open(os.path.join(folder, manifest["calibration"]), "rb") as f:
            cal = f.read()
        if first is None:
            first, calibration = manifest, cal
            os.makedirs(os.path.join(out, "frames"))
            with open(os.path.join(out, manifest["calibration"]), "wb") as f:
                f.write(cal)
        else:
            for key in ("format", "version", "crop", "sensor", "view"):
                if manifest.get(key) != first.get(key):
                    fail("%s: %s %r differs from the first folder's %r" % (folder, key, manifest.get(key), first.get(key)))
            if cal != calibration:
                fail(folder + ": calibration differs from the first folder's")
        for entry in manifest["frames"]:
            index = len(frames)
            joined = {"index": index, "t_us": index * FRAME_PERIOD_US}
            for key in FRAME_FILES:
                if key not in entry:
                    continue
                src = os.path.join(folder, entry[key])
                suffix = os.path.basename(entry[key]).split(".", 1)[1]
                name = "frames/%06d.%s" % (index, suffix)
                if key == "truth":
                    with open(src) as f:
                        text = renumber_truth(f.read(), index, src)
                    with open(os.path.join(out, name), "w") as f:
                        f.write(text)
                else:
                    place(src, os.path.join(out, name))
                joined[key] = name
            frames.append(joined)
    manifest = dict(first)
    manifest["generator"] = "joined: " + ", ".join(sources)
    manifest["frames"] = frames
    with open(os.path.join(out, "manifest.json"), "w") as f:
        json.dump(manifest, f, indent=2)
        f.write("\n")
    print("join_replay: %d frames from %d folders into %s" % (len(frames), len(inputs), out))


if __name__ == "__main__":
    main(sys.argv)
