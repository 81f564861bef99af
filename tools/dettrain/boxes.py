"""Truth fruit boxes of far-view replay frames, the detector's input and output as the firmware
handles them, and the detection metrics (IoU matching, precision, recall, AP of the litchi
long/close paper's eq. 8).

Truth boxes. A fruit's box is the bounding box of its pixels in instances.png (the truth id of
every pixel, REPLAY-FORMAT.md), in colour-image edge coordinates (pixel (u, v) covers [u, u + 1)):
the box an annotator draws around the visible part. A fruit counts as visible, and must be found,
when truth.json gives it at least `floor` visible pixels (default VISIBLE_FLOOR); fruits with
fewer visible pixels but some are "ignored": a detection matching one is neither a true nor a
false positive, and a missed one is not a miss (as COCO's ignore regions).

Firmware counterparts: input placement is algorithms/segmentation/dnn/net_input.cpp placeInput,
the decoder algorithms/detection/yolo_decoder.cpp (YOLOv5's non_max_suppression, one class per
box, per-class NMS, max_det, boxes mapped back and clipped).
"""
import json
import os

import cv2
import numpy as np

# A far view's smallest whole litchi (24 mm across at 1.4 m) covers about 200 px of the 1280x720
# colour image; a fruit more than half hidden by leaves is not asked for.
VISIBLE_FLOOR = 100


# ---------------------------------------------------------------------------------------------
# Replay frames and their truth


def far_frames(folder):
    """Yields (name, colour RGB uint8 HxWx3, truth dict, instances uint16 HxW) per truth frame."""
    with open(os.path.join(folder, "manifest.json")) as f:
        manifest = json.load(f)
    for fr in manifest["frames"]:
        if "truth" not in fr or "instances" not in fr:
            continue
        bgr = cv2.imread(os.path.join(folder, fr["colour"]), cv2.IMREAD_COLOR)
        inst = cv2.imread(os.path.join(folder, fr["instances"]), cv2.IMREAD_UNCHANGED)
        with open(os.path.join(folder, fr["truth"])) as f:
            truth = json.load(f)
        if bgr is None or inst is None or inst.shape != bgr.shape[:2]:
            raise SystemExit("dettrain: %s: frame %d: cannot read %s or %s, or their sizes differ" %
                             (folder, fr["index"], fr["colour"], fr["instances"]))
        yield "%s/%d" % (os.path.basename(folder.rstrip("/")), fr["index"]), bgr[:, :, ::-1].copy(), truth, inst


def fruit_boxes(truth, instances, floor=VISIBLE_FLOOR):
    """(boxes, ignored): float64 arrays [n, 4] of x0 y0 x1 y1 (colour edge coordinates) of the
    fruits with visible_px >= floor, and of those with 0 < visible_px < floor."""
    fruits = [o for o in truth["objects"] if o["kind"] == "fruit" and o["visible_px"] > 0]
    ids = np.array([o["id"] for o in fruits], np.int64)
    boxes = {}
    if len(ids):
        ys, xs = np.nonzero(np.isin(instances, ids))
        vals = instances[ys, xs].astype(np.int64)
        order = np.argsort(vals, kind="stable")
        vals, xs, ys = vals[order], xs[order], ys[order]
        starts = np.flatnonzero(np.r_[True, vals[1:] != vals[:-1]])
        ends = np.r_[starts[1:], len(vals)]
        for s, e in zip(starts, ends):
            boxes[int(vals[s])] = (xs[s:e].min(), ys[s:e].min(), xs[s:e].max() + 1, ys[s:e].max() + 1)
    keep, ignore = [], []
    for o in fruits:
        if o["id"] not in boxes:
            continue
        (keep if o["visible_px"] >= floor else ignore).append(boxes[o["id"]])
    as_array = lambda b: np.asarray(b, np.float64).reshape(-1, 4)
    return as_array(keep), as_array(ignore)


# ---------------------------------------------------------------------------------------------
# The network's input and output


def placement(colour_w, colour_h, in_w, in_h, letterbox):
    """(content_w, content_h, left, top) as the firmware's placeInput (Python's round is half to
    even like std::nearbyint)."""
    if not letterbox:
        return in_w, in_h, 0, 0
    r = min(in_w / colour_w, in_h / colour_h)
    w = min(max(int(round(colour_w * r)), 1), in_w)
    h = min(max(int(round(colour_h * r)), 1), in_h)
    return w, h, (in_w - w) // 2, (in_h - h) // 2


RESIZE = {"area": cv2.INTER_AREA, "linear": cv2.INTER_LINEAR, "nearest": cv2.INTER_NEAREST}
LETTERBOX_PAD = 114


def network_image(colour_rgb, card):
    """The colour frame as the network sees it, uint8 RGB in_h x in_w x 3 (before scale)."""
    inp, out = card["input"], card["output"]
    h, w = colour_rgb.shape[:2]
    cw, ch, left, top = placement(w, h, inp["width"], inp["height"], out["letterbox"])
    img = np.full((inp["height"], inp["width"], 3), LETTERBOX_PAD, np.uint8)
    img[top:top + ch, left:left + cw] = cv2.resize(colour_rgb, (cw, ch), interpolation=RESIZE[inp["resize"]])
    if inp["channel_order"] == "bgr":
        img = img[:, :, ::-1]
    return img


def blob(images_uint8, card):
    """N x H x W x 3 uint8 -> N x 3 x H x W float32: value x scale, - mean, / std, in float32."""
    inp = card["input"]
    x = images_uint8.astype(np.float32) * np.float32(inp["scale"])
    x = (x - np.asarray(inp["mean"], np.float32)) / np.asarray(inp["std"], np.float32)
    return np.ascontiguousarray(x.transpose(0, 3, 1, 2))


def box_mapping(colour_w, colour_h, card):
    """(scale_x, scale_y, offset_x, offset_y): input px -> colour px as BoxMapping::fromPlacement."""
    inp = card["input"]
    cw, ch, left, top = placement(colour_w, colour_h, inp["width"], inp["height"], card["output"]["letterbox"])
    return np.float32(colour_w / cw), np.float32(colour_h / ch), np.float32(left), np.float32(top)


def iou_matrix(a, b):
    """IoU of every box of a [n, 4] with every box of b [m, 4] (corners); 0 for an empty union."""
    a = np.asarray(a, np.float64).reshape(-1, 4)
    b = np.asarray(b, np.float64).reshape(-1, 4)
    iw = np.minimum(a[:, None, 2], b[None, :, 2]) - np.maximum(a[:, None, 0], b[None, :, 0])
    ih = np.minimum(a[:, None, 3], b[None, :, 3]) - np.maximum(a[:, None, 1], b[None, :, 1])
    inter = np.clip(iw, 0, None) * np.clip(ih, 0, None)
    area = lambda x: (x[:, 2] - x[:, 0]) * (x[:, 3] - x[:, 1])
    union = area(a)[:, None] + area(b)[None, :] - inter
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(union > 0, inter / np.where(union > 0, union, 1), 0.0)


def decode(rows, colour_w, colour_h, card, confidence=None, max_det=256):
    """YOLOv5 rows [N, 5 + C] (float32) -> detections [k, 6]: x0 y0 x1 y1 (colour px), score, class,
    highest score first, as yolo_decoder.cpp: obj > conf, score = obj x best class > conf, per-class
    greedy NMS at the card's iou (a box goes when its IoU with a kept one is > iou), max_det, mapped
    back and clipped. `confidence` overrides the card's (0 keeps every row with a score > 0, for the
    precision-recall curve). Arithmetic in float32 as the firmware's."""
    out = card["output"]
    conf = np.float32(out["confidence"] if confidence is None else confidence)
    rows = np.asarray(rows, np.float32).reshape(-1, rows.shape[-1])
    finite = np.isfinite(rows).all(1)
    obj = rows[:, 4]
    cls = np.argmax(rows[:, 5:], 1)
    score = obj * rows[np.arange(len(rows)), 5 + cls]
    keep = finite & (obj > conf) & (score > conf)
    idx = np.flatnonzero(keep)
    idx = idx[np.lexsort((idx, -score[idx]))]  # score descending, then row
    half_w, half_h = np.float32(0.5) * rows[idx, 2], np.float32(0.5) * rows[idx, 3]
    corners = np.stack([rows[idx, 0] - half_w, rows[idx, 1] - half_h, rows[idx, 0] + half_w,
                        rows[idx, 1] + half_h], 1).astype(np.float32)
    iou_thr = np.float32(out["iou"])
    kept = []
    kept_corners = np.zeros((min(max_det, len(idx)), 4), np.float32)
    kept_cls = np.zeros(len(kept_corners), np.int64)
    for i in range(len(idx)):
        if len(kept) >= max_det:
            break
        n = len(kept)
        if n and np.any((kept_cls[:n] == cls[idx[i]]) & (_iou32(corners[i], kept_corners[:n]) > iou_thr)):
            continue
        kept_corners[n], kept_cls[n] = corners[i], cls[idx[i]]
        kept.append(i)
    sx, sy, ox, oy = box_mapping(colour_w, colour_h, card)
    det = np.zeros((len(kept), 6), np.float64)
    for j, i in enumerate(kept):
        x0, y0, x1, y1 = corners[i]
        det[j, 0] = np.clip((x0 - ox) * sx, 0, colour_w)
        det[j, 1] = np.clip((y0 - oy) * sy, 0, colour_h)
        det[j, 2] = np.clip((x1 - ox) * sx, 0, colour_w)
        det[j, 3] = np.clip((y1 - oy) * sy, 0, colour_h)
        det[j, 4] = score[idx[i]]
        det[j, 5] = cls[idx[i]]
    return det


def _iou32(a, b):
    """IoU of box a [4] with boxes b [n, 4] in float32, as boxIou() in yolo_decoder.cpp."""
    iw = np.minimum(a[2], b[:, 2]) - np.maximum(a[0], b[:, 0])
    ih = np.minimum(a[3], b[:, 3]) - np.maximum(a[1], b[:, 1])
    inter = np.maximum(iw, np.float32(0)) * np.maximum(ih, np.float32(0))
    union = (a[2] - a[0]) * (a[3] - a[1]) + (b[:, 2] - b[:, 0]) * (b[:, 3] - b[:, 1]) - inter
    return np.where(union > 0, inter / np.where(union > 0, union, np.float32(1)), np.float32(0))


# ---------------------------------------------------------------------------------------------
# Metrics


def match_frame(det, truth_boxes, ignored, iou=0.5):
    """Greedy matching in score order, as VOC and COCO do: each detection takes the unmatched
    truth box it overlaps most at IoU >= iou; a detection that matches none may instead match an
    ignored box (then it is dropped). Returns (scores, is_tp) of the detections kept, and the
    number of truth boxes. `det` [k, 6] (decode's rows) in score order."""
    det = np.asarray(det, np.float64).reshape(-1, 6)
    ov = iou_matrix(det[:, :4], truth_boxes)
    ov_ign = iou_matrix(det[:, :4], ignored)
    taken = np.zeros(len(truth_boxes), bool)
    scores, tp = [], []
    for i in range(len(det)):
        best, j = -1.0, -1
        for t in range(len(truth_boxes)):
            if not taken[t] and ov[i, t] >= iou and ov[i, t] > best:
                best, j = ov[i, t], t
        if j >= 0:
            taken[j] = True
            scores.append(det[i, 4])
            tp.append(True)
        elif len(ignored) and ov_ign[i].max() >= iou:
            continue
        else:
            scores.append(det[i, 4])
            tp.append(False)
    return np.asarray(scores, np.float64), np.asarray(tp, bool), len(truth_boxes)


def pr_curve(scores, is_tp, n_truth):
    """Precision and recall after each detection, all frames pooled, highest score first (ties
    keep their order)."""
    order = np.argsort(-np.asarray(scores), kind="stable")
    tp = np.cumsum(np.asarray(is_tp, np.float64)[order])
    fp = np.cumsum(1.0 - np.asarray(is_tp, np.float64)[order])
    recall = tp / max(n_truth, 1)
    precision = tp / np.maximum(tp + fp, 1e-12)
    return precision, recall


def average_precision(scores, is_tp, n_truth):
    """Eq. 8, AP = integral of p(r) dr over [0, 1], with the all-point interpolation of VOC 2010+
    and COCO: p(r) is the precision envelope (the highest precision at any recall >= r), integrated
    exactly as a step function over the recall points. 0 when there is no truth."""
    if n_truth == 0:
        return 0.0
    precision, recall = pr_curve(scores, is_tp, n_truth)
    r = np.concatenate([[0.0], recall, [recall[-1] if len(recall) else 0.0]])
    p = np.concatenate([[0.0], precision, [0.0]])
    p = np.maximum.accumulate(p[::-1])[::-1]
    steps = np.flatnonzero(r[1:] != r[:-1])
    return float(np.sum((r[steps + 1] - r[steps]) * p[steps + 1]))


def precision_recall_at(scores, is_tp, n_truth, confidence):
    """(precision, recall, tp, fp) of the detections with score > confidence."""
    sel = np.asarray(scores) > confidence
    tp = int(np.sum(np.asarray(is_tp)[sel]))
    fp = int(np.sum(sel)) - tp
    return (tp / (tp + fp) if tp + fp else 0.0), (tp / n_truth if n_truth else 0.0), tp, fp
