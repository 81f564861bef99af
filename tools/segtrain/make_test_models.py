#!/usr/bin/python3
"""Writes the tiny ONNX test models of the DNN segmenter, their model cards and the PyTorch
reference output, into tests/data/dnn/ (a few KB in all; committed).

  /usr/bin/python3 tools/segtrain/make_test_models.py [--out tests/data/dnn]

Needs Debian's python3-torch, python3-onnx and python3-numpy. The weights are seeded random
numbers (every class wins somewhere on the test image): these models test the segmenter's plumbing and its checks, not segmentation quality.

  tiny_seg.onnx               3 classes, input 64x48, output 32x24 (stride 2); matches its card
  tiny_seg_two_classes.onnx   gives 2 channels; its card names 3 classes (class count mismatch)
  tiny_seg_wrong_size.onnx    gives 64x48 (stride 1); its card says 32x24 (output size mismatch)
  tiny_seg_input.rgb          a 64x48 RGB8 test image, rows top to bottom (9216 bytes)
  tiny_seg_logits.f32         tiny_seg's output on that image in PyTorch: float32 little-endian,
                              [1, 3, 24, 32] in NCHW order, after the card's scale, mean and std
                              (in float32)

The mismatched models carry their correct sha256, so that the shape check is what refuses them.
"""

import argparse
import hashlib
import os

import numpy as np
import torch
from torch import nn

INPUT_W, INPUT_H = 64, 48
SCALE = 1.0 / 255.0
MEAN = (0.485, 0.456, 0.406)   # ImageNet statistics, as the litchi paper's DeepLabv3 backbone
STD = (0.229, 0.224, 0.225)
CLASSES = ("background", "fruit", "twig")
SEED = 5


class TinySeg(nn.Module):
    """Three convolutions: 3 -> 8 (3x3, stride `stride`) -> 8 (3x3) -> `classes` (1x1)."""

    def __init__(self, classes, stride):
        super().__init__()
        self.body = nn.Sequential(
            nn.Conv2d(3, 8, 3, stride=stride, padding=1), nn.ReLU(),
            nn.Conv2d(8, 8, 3, padding=1), nn.ReLU(),
            nn.Conv2d(8, classes, 1))
        # Wider than PyTorch's default initialisation, so that the logits (up to about 10) vary
        # over the image and every class wins somewhere.
        for layer in self.body:
            if isinstance(layer, nn.Conv2d):
                nn.init.normal_(layer.weight, 0.0, 0.4)
                nn.init.normal_(layer.bias, 0.0, 0.2)

    def forward(self, x):
        return self.body(x)


def test_image():
    """Sky-blue to green background, a red disc (fruit-like), a brown diagonal band (twig-like)."""
    y, x = np.mgrid[0:INPUT_H, 0:INPUT_W]
    img = np.zeros((INPUT_H, INPUT_W, 3), np.float64)
    img[..., 0] = 60 + 40 * x / INPUT_W
    img[..., 1] = 120 + 100 * y / INPUT_H
    img[..., 2] = 200 - 120 * y / INPUT_H
    disc = (x - 20) ** 2 + (y - 16) ** 2 < 9 ** 2
    img[disc] = (200, 30, 40)
    band = np.abs((x - 30) - 0.8 * (y - 10)) < 2.5
    img[band] = (110, 70, 40)
    noise = np.random.default_rng(SEED).integers(-8, 9, img.shape)
    return np.clip(img + noise, 0, 255).astype(np.uint8)


def normalised(img):
    """The card's preprocessing in float32, step by step: (pixel * scale - mean[c]) / std[c], NCHW
    (as tools/segtrain/train.py and DnnSegmenter compute it)."""
    v = img.astype(np.float32) * np.float32(SCALE)
    v = (v - np.asarray(MEAN, np.float32)) / np.asarray(STD, np.float32)
    return torch.from_numpy(np.ascontiguousarray(v.transpose(2, 0, 1)[None]))


def export(model, path):
    model.eval()
    dummy = torch.zeros(1, 3, INPUT_H, INPUT_W)
    torch.onnx.export(model, dummy, path, input_names=["input"], output_names=["logits"], opset_version=11,
                      do_constant_folding=True)


def sha256(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def write_card(path, model_file, classes, out_w, out_h):
    names = ", ".join(f'"{c}"' for c in classes)
    text = f"""# Test fixture of the DNN segmenter, written by tools/segtrain/make_test_models.py.
card = 1
kind = "segmentation"
model = "{model_file}"
sha256 = "{sha256(os.path.join(os.path.dirname(path), model_file))}"

[input]
width = {INPUT_W}
height = {INPUT_H}
channel_order = "rgb"
scale = {SCALE!r}
mean = [{MEAN[0]}, {MEAN[1]}, {MEAN[2]}]
std = [{STD[0]}, {STD[1]}, {STD[2]}]
resize = "area"
layout = "nchw"

[output]
layout = "nchw"
width = {out_w}
height = {out_h}
classes = [{names}]
decision = "argmax"

[provenance]
trained_on = "nothing: seeded random weights (a test fixture)"
command = "/usr/bin/python3 tools/segtrain/make_test_models.py"
seed = {SEED}
"""
    with open(path, "w") as f:
        f.write(text)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default="tests/data/dnn")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    torch.manual_seed(SEED)
    variants = [  # name, channels, stride, what the card claims
        ("tiny_seg", 3, 2, CLASSES, INPUT_W // 2, INPUT_H // 2),
        ("tiny_seg_two_classes", 2, 2, CLASSES, INPUT_W // 2, INPUT_H // 2),
        ("tiny_seg_wrong_size", 3, 1, CLASSES, INPUT_W // 2, INPUT_H // 2),
    ]
    models = {}
    for name, channels, stride, classes, out_w, out_h in variants:
        model = TinySeg(channels, stride)
        onnx_path = os.path.join(args.out, name + ".onnx")
        export(model, onnx_path)
        write_card(os.path.join(args.out, name + ".card.toml"), name + ".onnx", classes, out_w, out_h)
        models[name] = model
    img = test_image()
    with open(os.path.join(args.out, "tiny_seg_input.rgb"), "wb") as f:
        f.write(img.tobytes())
    with torch.no_grad():
        logits = models["tiny_seg"](normalised(img)).numpy()
    assert logits.shape == (1, 3, INPUT_H // 2, INPUT_W // 2), logits.shape
    with open(os.path.join(args.out, "tiny_seg_logits.f32"), "wb") as f:
        f.write(logits.astype("<f4").tobytes())
    for entry in sorted(os.listdir(args.out)):
        print(f"{os.path.getsize(os.path.join(args.out, entry)):7d}  {os.path.join(args.out, entry)}")


if __name__ == "__main__":
    main()
