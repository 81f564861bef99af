"""The far survey's bunches against the truth bunches of far-view replay folders: what
`pickline --profile bunch_survey --targets-out FILE` gave, scored per frame.

Frames. The firmware's bunch boxes and approach points are in the colour camera frame
(algorithms/pipelines/bunch_survey); the truth is in the depth camera frame (REPLAY-FORMAT.md):
truth points go through calibration.json's depth_to_colour first (a box: the axis-aligned box of
its eight transformed corners).

Which truth bunches count. A bunch is "findable" when at least MIN_VISIBLE_FRUITS of its fruits
have >= floor visible pixels (boxes.VISIBLE_FLOOR): DBSCAN with MinPts 2 and "more than MinPts"
needs three points for a cluster. Others are ignored: a predicted bunch matched to one is neither
right nor wrong.

Matching. A predicted bunch covers a truth bunch by the share of the truth bunch's visible fruits
(>= floor px) whose camera-facing surface point lies in the predicted box widened by
MERGE_MARGIN_MM (the firmware's fruit points are those surface points; the truth box encloses
whole spheres, hidden fruits included, so box centres differ by tens of mm even for a perfect
cluster). Predicted and truth bunches are paired one to one by optimal assignment (Hungarian) on
that share, a pair allowed when it is at least `share` (default MIN_SHARE). Matched findable
bunches are true positives; a predicted bunch left unmatched is a false positive, one matched to
an unfindable bunch is neither.

Figures: bunch precision and recall; fruit count error (predicted fruit_count minus the bunch's
fruits with >= floor visible px, i.e. the ones the detector was asked for); approach point error
(|predicted approach - truth approach|; the truth's point is on the line of sight 100 mm in front
of the box, the firmware's level with the box's top: the two rules differ, see the README); and
separation against the gap: for each pair of findable truth bunches of a frame, the gap is the
smallest distance between the surfaces of a fruit of one and a fruit of the other (all their
fruits, hidden or not: the physical gap, as the paper measured it), and the pair is separated when
both are matched, to different predicted bunches (the assignment is one to one). A pair not
separated is "merged" when one predicted bunch's box holds (within MERGE_MARGIN_MM) the camera-
facing surface point of a visible fruit of each (the two became one cluster), else "missed" (a
bunch was not found as a cluster of its own or at all). Neighbours are the pairs whose gap is under
NEIGHBOUR_GAP_MM; farther pairs are not counted.
"""
import json
import os

import numpy as np

import boxes

MIN_VISIBLE_FRUITS = 3
MIN_SHARE = 0.5  # a predicted bunch holding half of a bunch's visible fruits is that bunch
NEIGHBOUR_GAP_MM = 100.0
GAP_BINS = ((None, 5.0), (5.0, 10.0), (10.0, 20.0), (20.0, 40.0), (40.0, NEIGHBOUR_GAP_MM))
# The firmware's fruit points are the visible surface at the box centre: the camera-facing point of
# a sphere, give or take depth noise (a few mm at 1.4 m) and the window median.
MERGE_MARGIN_MM = 10.0


def colour_from_depth(calibration):
    e = calibration["depth_to_colour"]
    return np.asarray(e["rotation"], np.float64).reshape(3, 3), np.asarray(e["translation_mm"], np.float64)


def transform_box(rot, t, lo, hi):
    corners = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])])
    c = corners @ rot.T + t
    return c.min(0), c.max(0)


def truth_bunches(truth, rot, t, floor):
    """Per truth bunch: dict of box (colour frame), centre, approach, fruit centres and radii
    (colour frame), visible fruit count, findable."""
    fruits = {o["id"]: o for o in truth["objects"] if o["kind"] == "fruit"}
    out = []
    for o in truth["objects"]:
        if o["kind"] != "bunch":
            continue
        lo, hi = transform_box(rot, t, np.asarray(o["box_min_mm"]), np.asarray(o["box_max_mm"]))
        members = [fruits[f] for f in o["fruits"] if f in fruits]
        centres = np.array([m["centre_mm"] for m in members], np.float64).reshape(-1, 3) @ rot.T + t
        radii = np.array([m["radius_mm"] for m in members], np.float64)
        seen = np.array([m["visible_px"] >= floor for m in members], bool)
        visible = int(seen.sum())
        # Camera-facing surface points of the visible fruits (the camera at the colour origin).
        dirs = centres / np.maximum(np.linalg.norm(centres, axis=1, keepdims=True), 1e-9)
        fronts = (centres - radii[:, None] * dirs)[seen]
        approach = np.asarray(o["approach_mm"], np.float64) @ rot.T + t if "approach_mm" in o else None
        out.append({"id": o["id"], "lo": lo, "hi": hi, "centre": 0.5 * (lo + hi), "approach": approach,
                    "centres": centres, "radii": radii, "visible": visible, "fronts": fronts,
                    "findable": visible >= MIN_VISIBLE_FRUITS})
    return out


def surface_gap(a, b):
    """Smallest distance between a fruit surface of bunch a and one of bunch b (mm; negative when
    two spheres overlap)."""
    d = np.linalg.norm(a["centres"][:, None, :] - b["centres"][None, :, :], axis=2)
    return float((d - a["radii"][:, None] - b["radii"][None, :]).min())


def covered_share(pred, t):
    """Share of t's visible fruits whose front point lies in the predicted box (widened by the margin)."""
    if len(t["fronts"]) == 0:
        return 0.0
    lo = np.asarray(pred["box_min_mm"]) - MERGE_MARGIN_MM
    hi = np.asarray(pred["box_max_mm"]) + MERGE_MARGIN_MM
    return float(np.mean(np.all((t["fronts"] >= lo) & (t["fronts"] <= hi), axis=1)))


def match(pred, truth, share):
    """Optimal one-to-one pairs (i_pred, j_truth), each covering at least `share` of the truth bunch."""
    from scipy.optimize import linear_sum_assignment
    if not pred or not truth:
        return []
    cover = np.array([[covered_share(p, t) for t in truth] for p in pred])
    rows, cols = linear_sum_assignment(np.where(cover >= share, cover, 0.0), maximize=True)
    return [(int(i), int(j)) for i, j in zip(rows, cols) if cover[i, j] >= share]


def holds_fruit_of(pred, t):
    """The predicted bunch's box, widened by MERGE_MARGIN_MM, holds a visible fruit's front point of t."""
    return covered_share(pred, t) > 0.0


def gap_bin(gap):
    """The bin of a gap under NEIGHBOUR_GAP_MM (a negative gap, overlapping spheres, is in the first)."""
    for k, (lo, hi) in enumerate(GAP_BINS):
        if (lo is None or gap >= lo) and gap < hi:
            return k
    raise ValueError("gap %g mm is not a neighbour's" % gap)


def bin_name(k):
    lo, hi = GAP_BINS[k]
    return "< %g mm" % hi if lo is None else "%g-%g mm" % (lo, hi)


class SurveyScore:
    def __init__(self):
        self.frames = 0
        self.error_frames = 0
        self.tp = self.fp = self.ignored = self.truth = self.unfindable = 0
        self.count_err = []
        self.approach_err = []
        self.centre_err = []
        self.pairs = [[0, 0, 0] for _ in GAP_BINS]  # [separated, merged, pairs] per bin

    def add_frame(self, pred, truth, share=MIN_SHARE):
        """pred: the targets line's bunches (dicts of the JSON); truth: truth_bunches()."""
        self.frames += 1
        pairs = match(pred, truth, share)
        matched_truth = {j: i for i, j in pairs}
        matched_pred = {i for i, _ in pairs}
        self.truth += sum(1 for t in truth if t["findable"])
        self.unfindable += sum(1 for t in truth if not t["findable"])
        for i, j in pairs:
            t = truth[j]
            if not t["findable"]:
                self.ignored += 1
                continue
            self.tp += 1
            p = pred[i]
            self.count_err.append(int(p["fruit_count"]) - t["visible"])
            c = 0.5 * (np.asarray(p["box_min_mm"]) + np.asarray(p["box_max_mm"]))
            self.centre_err.append(float(np.linalg.norm(c - t["centre"])))
            if t["approach"] is not None and "approach_mm" in p:
                self.approach_err.append(float(np.linalg.norm(np.asarray(p["approach_mm"]) - t["approach"])))
        self.fp += sum(1 for i in range(len(pred)) if i not in matched_pred)
        findable = [j for j, t in enumerate(truth) if t["findable"]]
        for x in range(len(findable)):
            for y in range(x + 1, len(findable)):
                a, b = findable[x], findable[y]
                gap = surface_gap(truth[a], truth[b])
                if gap >= NEIGHBOUR_GAP_MM:
                    continue
                k = gap_bin(gap)
                self.pairs[k][2] += 1
                if a in matched_truth and b in matched_truth and matched_truth[a] != matched_truth[b]:
                    self.pairs[k][0] += 1
                elif any(holds_fruit_of(p, truth[a]) and holds_fruit_of(p, truth[b]) for p in pred):
                    self.pairs[k][1] += 1

    def lines(self):
        prec = self.tp / (self.tp + self.fp) if self.tp + self.fp else 0.0
        rec = self.tp / self.truth if self.truth else 0.0
        stat = lambda v: ("mean %.1f, median %.1f, 90th percentile %.1f (n %d)" %
                          (np.mean(v), np.median(v), np.percentile(v, 90), len(v))) if v else "n 0"
        ce = np.asarray(self.count_err, np.float64)
        out = ["%d frames (%d failed); %d findable truth bunches (>= %d fruits of >= %d visible px), %d not findable" %
               (self.frames, self.error_frames, self.truth, MIN_VISIBLE_FRUITS, boxes.VISIBLE_FLOOR, self.unfindable),
               "bunches: precision %.4f recall %.4f (%d matched, %d false, %d matched to unfindable ones)" %
               (prec, rec, self.tp, self.fp, self.ignored)]
        if len(ce):
            out.append("fruit count error (predicted - visible truth): mean %+.2f, mean |.| %.2f, exact %d of %d" %
                       (ce.mean(), np.abs(ce).mean(), int((ce == 0).sum()), len(ce)))
        out.append("box centre error (mm): " + stat(self.centre_err))
        out.append("approach point error (mm): " + stat(self.approach_err))
        out.append("separation of neighbouring findable bunches (gap < %g mm) against their gap (nearest fruit "
                   "surfaces):" % NEIGHBOUR_GAP_MM)
        for k in range(len(GAP_BINS)):
            s, m, n = self.pairs[k]
            out.append("  %-10s %4d pairs: %4d separated%s, %4d merged, %4d with a bunch missed%s" % (
                bin_name(k), n, s, " (%.1f %%)" % (100.0 * s / n) if n else "", m, n - s - m,
                "; separated of separated + merged %.1f %%" % (100.0 * s / (s + m)) if s + m else ""))
        return out


def score_run(folders_targets, share=MIN_SHARE, floor=boxes.VISIBLE_FLOOR):
    """folders_targets: [(replay folder, targets file)] -> SurveyScore."""
    score = SurveyScore()
    for folder, targets in folders_targets:
        with open(os.path.join(folder, "manifest.json")) as f:
            manifest = json.load(f)
        with open(os.path.join(folder, manifest.get("calibration", "calibration.json"))) as f:
            rot, t = colour_from_depth(json.load(f))
        lines = {}
        with open(targets) as f:
            for line in f:
                if line.strip():
                    d = json.loads(line)
                    lines[d["frame"]] = d
        for fr in manifest["frames"]:
            if "truth" not in fr:
                continue
            with open(os.path.join(folder, fr["truth"])) as f:
                truth = truth_bunches(json.load(f), rot, t, floor)
            d = lines.get(fr["index"])
            if d is None or d.get("status") != "ok":
                score.error_frames += 1
                pred = []
            else:
                pred = d.get("bunches", [])
            score.add_frame(pred, truth, share)
    return score
