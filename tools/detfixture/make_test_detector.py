#!/usr/bin/python3
"""Writes the tiny YOLOv5-layout ONNX test detector of the DNN detector, its model card and the
PyTorch reference output and detections, into tests/data/detection/ (about 20 KB in all; committed).

  /usr/bin/python3 tools/detfixture/make_test_detector.py [--out tests/data/detection]

Needs Debian's python3-torch, python3-onnx and python3-numpy. The weights are seeded random
numbers: the model tests the detector's plumbing and checks, not detection.

The network is YOLOv5's shape in miniature: two 3x3 convolutions to strides 8 and 16 on a 64x64
input, a 1x1 head per stride with 3 anchors of (5 + 1) channels, and YOLOv5's Detect decoding as
exported (view to [1, 3, 6, ny, nx], permute to [1, 3, ny, nx, 6], sigmoid, then
xy = (2 s - 0.5 + grid) * stride, wh = (2 s)^2 * anchor, objectness and class score s), written with
products and sums only; the outputs of both strides are concatenated into [1, 240, 6].

  tiny_det.onnx              input 64x64 RGB, output [1, 240, 6]; matches its card (letterbox)
  tiny_det_wrong_rows.onnx   the same network on one stride, [1, 192, 6]; its card says 240 rows
  tiny_det_input.rgb         a 64x64 RGB8 test image, rows top to bottom (12288 bytes)
  tiny_det_output.f32        tiny_det's output on it in PyTorch: float32 little-endian [1, 240, 6]
  tiny_det_expected.txt      the detections a YOLOv5 decoder gives from that output at the card's
                             thresholds (numpy, this script): one line "x0 y0 x1 y1 score class"
                             per detection in input pixels, highest score first

The script refuses a seed whose scores or overlaps lie within 1e-3 of a threshold, so that float
differences between PyTorch and OpenCV dnn cannot change the expected detections.
"""

import argparse
import hashlib
import os

import numpy as np
import torch
from torch import nn

SIZE = 64
SCALE = 1.0 / 255.0
MEAN = (0.0, 0.0, 0.0)   # YOLOv5: pixels / 255, no mean or std
STD = (1.0, 1.0, 1.0)
CONFIDENCE = 0.25
IOU = 0.45
SEED = 3
ANCHORS = {8: ((10, 13), (16, 30), (33, 23)), 16: ((30, 61), (62, 45), (59, 119))}  # YOLOv5s P3, P4
NO = 6  # 5 + 1 class


class Head(nn.Module):
    """YOLOv5 Detect for one stride, with the decoding constants precomputed."""

    def __init__(self, channels, stride):
        super().__init__()
        self.conv = nn.Conv2d(channels, 3 * NO, 1)
        ny = nx = SIZE // stride
        self.shape = (1, 3, NO, ny, nx)
        yv, xv = torch.meshgrid(torch.arange(ny), torch.arange(nx), indexing="ij")
        p = torch.zeros(1, 3, ny, nx, NO)
        q = torch.zeros(1, 3, ny, nx, NO)
        r = torch.zeros(1, 3, ny, nx, NO)
        p[..., 0:2] = 2.0 * stride
        r[..., 0] = (xv.float() - 0.5) * stride
        r[..., 1] = (yv.float() - 0.5) * stride
        for a, (aw, ah) in enumerate(ANCHORS[stride]):
            q[:, a, :, :, 2] = 4.0 * aw
            q[:, a, :, :, 3] = 4.0 * ah
        p[..., 4:] = 1.0
        self.register_buffer("p", p)
        self.register_buffer("q", q)
        self.register_buffer("r", r)
        self.rows = 3 * ny * nx

    def forward(self, x):
        s = torch.sigmoid(self.conv(x).view(*self.shape).permute(0, 1, 3, 4, 2))
        # (2 s - 0.5 + grid) * stride, (2 s)^2 * anchor, s: as YOLOv5's Detect, as s (s q + p) + r.
        y = s * (s * self.q + self.p) + self.r
        return y.reshape(1, self.rows, NO)


class TinyDet(nn.Module):
    def __init__(self, strides):
        super().__init__()
        self.c8 = nn.Sequential(nn.Conv2d(3, 8, 3, stride=2, padding=1), nn.ReLU(),
                                nn.Conv2d(8, 8, 3, stride=2, padding=1), nn.ReLU(),
                                nn.Conv2d(8, 8, 3, stride=2, padding=1), nn.ReLU())
        self.c16 = nn.Sequential(nn.Conv2d(8, 8, 3, stride=2, padding=1), nn.ReLU())
        self.strides = strides
        self.h8 = Head(8, 8)
        self.h16 = Head(8, 16)
        for m in self.modules():
            if isinstance(m, nn.Conv2d):
                nn.init.normal_(m.weight, 0.0, 0.5)
                nn.init.normal_(m.bias, 0.0, 0.5)

    def forward(self, x):
        f8 = self.c8(x)
        outs = [self.h8(f8)]
        if 16 in self.strides:
            outs.append(self.h16(self.c16(f8)))
        return torch.cat(outs, 1) if len(outs) > 1 else outs[0]


def test_image():
    """Green-brown background with red discs (litchi-like) of a few sizes."""
    y, x = np.mgrid[0:SIZE, 0:SIZE]
    img = np.zeros((SIZE, SIZE, 3), np.float64)
    img[..., 0] = 70 + 30 * x / SIZE
    img[..., 1] = 110 + 60 * y / SIZE
    img[..., 2] = 50
    for cx, cy, r in ((16, 18, 7), (26, 22, 6), (44, 40, 9), (50, 14, 5)):
        img[(x - cx) ** 2 + (y - cy) ** 2 < r * r] = (200, 40, 50)
    noise = np.random.default_rng(SEED).integers(-6, 7, img.shape)
    return np.clip(img + noise, 0, 255).astype(np.uint8)


def normalised(img):
    v = img.astype(np.float32) * np.float32(SCALE)
    v = (v - np.asarray(MEAN, np.float32)) / np.asarray(STD, np.float32)
    return torch.from_numpy(np.ascontiguousarray(v.transpose(2, 0, 1)[None]))


def iou(a, b):
    iw = min(a[2], b[2]) - max(a[0], b[0])
    ih = min(a[3], b[3]) - max(a[1], b[1])
    inter = max(iw, 0.0) * max(ih, 0.0)
    union = (a[2] - a[0]) * (a[3] - a[1]) + (b[2] - b[0]) * (b[3] - b[1]) - inter
    return inter / union if union > 0 else 0.0


def decode(out):
    """YOLOv5 non_max_suppression for one class: obj > conf, score = obj * cls > conf, greedy NMS.
    Also returns the smallest distance of any score or overlap to its threshold."""
    rows = out[0].astype(np.float64)
    margin = 1.0
    cands = []
    for i, r in enumerate(rows):
        margin = min(margin, abs(r[4] - CONFIDENCE))
        if r[4] <= CONFIDENCE:
            continue
        score = r[4] * r[5]
        margin = min(margin, abs(score - CONFIDENCE))
        if score <= CONFIDENCE:
            continue
        cands.append((score, i, (r[0] - r[2] / 2, r[1] - r[3] / 2, r[0] + r[2] / 2, r[1] + r[3] / 2)))
    cands.sort(key=lambda c: (-c[0], c[1]))
    kept = []
    for score, i, box in cands:
        overlaps = [iou(box, k[2]) for k in kept]
        margin = min([margin] + [abs(o - IOU) for o in overlaps])
        if all(o <= IOU for o in overlaps):
            kept.append((score, i, box))
    return kept, margin


def export(model, path):
    model.eval()
    torch.onnx.export(model, torch.zeros(1, 3, SIZE, SIZE), path, input_names=["images"], output_names=["output0"],
                      opset_version=11, do_constant_folding=True)


def sha256(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def write_card(path, model_file, rows):
    text = f"""# Test fixture of the DNN detector, written by tools/detfixture/make_test_detector.py.
card = 1
kind = "detection"
model = "{model_file}"
sha256 = "{sha256(os.path.join(os.path.dirname(path), model_file))}"

[input]
width = {SIZE}
height = {SIZE}
channel_order = "rgb"
scale = {SCALE!r}
mean = [{MEAN[0]}, {MEAN[1]}, {MEAN[2]}]
std = [{STD[0]}, {STD[1]}, {STD[2]}]
resize = "linear"
layout = "nchw"

[output]
layout = "yolov5"
classes = ["litchi"]
rows = {rows}
letterbox = true
confidence = {CONFIDENCE}
iou = {IOU}

[provenance]
trained_on = "nothing: seeded random weights (a test fixture)"
command = "/usr/bin/python3 tools/detfixture/make_test_detector.py"
seed = {SEED}
"""
    with open(path, "w") as f:
        f.write(text)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default="tests/data/detection")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    torch.manual_seed(SEED)
    model = TinyDet((8, 16))
    wrong = TinyDet((8,))
    wrong.load_state_dict(model.state_dict())
    img = test_image()
    with torch.no_grad():
        out = model(normalised(img)).numpy()
    assert out.shape == (1, 240, NO), out.shape
    kept, margin = decode(out)
    assert len(kept) >= 3, f"seed {SEED}: only {len(kept)} detections"
    assert margin > 1e-3, f"seed {SEED}: a score or overlap lies {margin:.2g} from its threshold"
    export(model, os.path.join(args.out, "tiny_det.onnx"))
    write_card(os.path.join(args.out, "tiny_det.card.toml"), "tiny_det.onnx", 240)
    export(wrong, os.path.join(args.out, "tiny_det_wrong_rows.onnx"))
    write_card(os.path.join(args.out, "tiny_det_wrong_rows.card.toml"), "tiny_det_wrong_rows.onnx", 240)
    with open(os.path.join(args.out, "tiny_det_input.rgb"), "wb") as f:
        f.write(img.tobytes())
    with open(os.path.join(args.out, "tiny_det_output.f32"), "wb") as f:
        f.write(out.astype("<f4").tobytes())
    with open(os.path.join(args.out, "tiny_det_expected.txt"), "w") as f:
        f.write(f"# x0 y0 x1 y1 score class, input pixels; confidence {CONFIDENCE}, iou {IOU}; "
                f"smallest threshold margin {margin:.3g}\n")
        for score, _, box in kept:
            f.write(f"{box[0]:.5f} {box[1]:.5f} {box[2]:.5f} {box[3]:.5f} {score:.6f} 0\n")
    print(f"{len(kept)} detections, threshold margin {margin:.3g}")
    for entry in sorted(os.listdir(args.out)):
        print(f"{os.path.getsize(os.path.join(args.out, entry)):7d}  {os.path.join(args.out, entry)}")


if __name__ == "__main__":
    main()
