"""Training and evaluation samples: colour frames with three-class label maps, from replay
folders (REPLAY-FORMAT.md; frames that carry labels.png) and from LabelMe folders (labelme.py),
brought to the network's input size the way the firmware's DNN segmenter does it."""
import json
import os

import cv2
import numpy as np

from classes import CLASSES, three_classes
import labelme


def replay_frames(folder):
    """Yields (name, colour RGB HxWx3 uint8, labels HxW uint8 in CLASSES) per labelled frame."""
    with open(os.path.join(folder, "manifest.json")) as f:
        manifest = json.load(f)
    for fr in manifest["frames"]:
        if "labels" not in fr:
            continue
        bgr = cv2.imread(os.path.join(folder, fr["colour"]), cv2.IMREAD_COLOR)
        truth = cv2.imread(os.path.join(folder, fr["labels"]), cv2.IMREAD_UNCHANGED)
        if bgr is None or truth is None:
            raise SystemExit("segtrain: %s: frame %d: cannot read %s or %s" %
                             (folder, fr["index"], fr["colour"], fr["labels"]))
        if truth.shape != bgr.shape[:2]:
            raise SystemExit("segtrain: %s: frame %d: labels %s, colour %s" %
                             (folder, fr["index"], truth.shape, bgr.shape[:2]))
        yield "%s/%s" % (os.path.basename(folder.rstrip("/")), fr["labels"]), \
            bgr[:, :, ::-1].copy(), three_classes(truth)


def labelme_frames(folder, class_map):
    for path in labelme.annotation_files(folder):
        colour, labels = labelme.read_annotation(path, class_map)
        yield path, colour, labels


def network_input(colour_rgb, width, height):
    """Colour frame -> input size with area interpolation (the card's resize = "area")."""
    return cv2.resize(colour_rgb, (width, height), interpolation=cv2.INTER_AREA)


def class_fractions(labels, width, height):
    """Share of each class's pixels in every output pixel (C x height x width, float32): the
    area-resized one-hot map, so a twig thinner than an output pixel is a fraction, not lost."""
    out = np.empty((len(CLASSES), height, width), np.float32)
    for c in range(len(CLASSES)):
        out[c] = cv2.resize((labels == c).astype(np.float32), (width, height),
                            interpolation=cv2.INTER_AREA)
    out /= out.sum(0, keepdims=True)
    return out


def labels_at_colour_size(pred, width, height):
    """Output-size label map -> colour size, nearest (the evaluation's upscaling)."""
    return cv2.resize(pred, (width, height), interpolation=cv2.INTER_NEAREST)


def confusion(truth, pred, classes=len(CLASSES)):
    """classes x classes pixel counts, [true][predicted]."""
    idx = truth.astype(np.int64).reshape(-1) * classes + pred.astype(np.int64).reshape(-1)
    return np.bincount(idx, minlength=classes * classes).reshape(classes, classes)


def ious(conf):
    """Per-class IoU (litchi eq. 6) of a confusion matrix; NaN for a class absent on both sides."""
    tp = np.diag(conf).astype(np.float64)
    denom = conf.sum(0) + conf.sum(1) - tp
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(denom > 0, tp / np.maximum(denom, 1), np.nan)
