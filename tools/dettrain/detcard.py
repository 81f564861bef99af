"""The model card of the demo detector (kind = "detection", docs/models.md): written beside the
ONNX file, read back as a dict with its sha256 checked."""
import os
import sys

sys.path.insert(1, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "segtrain"))
from card import _floats, _string, card_path, sha256_of, write_card_sections  # noqa: E402

try:
    import tomllib
except ImportError:  # Python < 3.11
    tomllib = None

WIDTH, HEIGHT = 512, 288   # the D435i's 1280x720 colour frame scaled by 0.4: no letterbox border
SCALE = 1.0 / 255.0        # YOLOv5's input: pixels / 255, no mean or std
MEAN = (0.0, 0.0, 0.0)
STD = (1.0, 1.0, 1.0)
RESIZE = "area"            # a 2.5x reduction: area averaging, not linear sampling, keeps small fruit
CLASSES = ("litchi",)
CONFIDENCE = 0.25          # YOLOv5 detect.py conf_thres (the operating point); scored at it
IOU = 0.45                 # YOLOv5 detect.py iou_thres


def card_dict(rows, confidence=CONFIDENCE, iou=IOU, width=WIDTH, height=HEIGHT):
    """The card's contents as read_card returns them (for training, before a file exists)."""
    return {"card": 1, "kind": "detection",
            "input": {"width": width, "height": height, "channel_order": "rgb", "scale": SCALE,
                      "mean": list(MEAN), "std": list(STD), "resize": RESIZE, "layout": "nchw"},
            "output": {"layout": "yolov5", "classes": list(CLASSES), "rows": rows, "letterbox": True,
                       "confidence": confidence, "iou": iou}}


def write_card(model_path, card, provenance):
    """NAME.card.toml beside NAME.onnx; provenance: dict of trained_on, command, seed."""
    inp, out = card["input"], card["output"]
    inputs = [
        "width = %d" % inp["width"],
        "height = %d" % inp["height"],
        'channel_order = "rgb"',
        "scale = %r" % inp["scale"],
        "mean = %s" % _floats(inp["mean"]),
        "std = %s" % _floats(inp["std"]),
        "resize = %s" % _string(inp["resize"]),
        'layout = "nchw"',
    ]
    outputs = [
        'layout = "yolov5"',
        "classes = [%s]" % ", ".join(_string(c) for c in out["classes"]),
        "rows = %d" % out["rows"],
        "letterbox = %s" % ("true" if out["letterbox"] else "false"),
        "confidence = %r" % out["confidence"],
        "iou = %r" % out["iou"],
    ]
    return write_card_sections(model_path, "detection", inputs, outputs, provenance)


def read_card(model_path):
    """The card of a detection model; SystemExit naming the file when it is not one or its sha256
    does not match the model."""
    path = card_path(model_path)
    if tomllib is None:
        raise SystemExit("dettrain: reading %s needs Python 3.11 (tomllib)" % path)
    with open(path, "rb") as f:
        card = tomllib.load(f)
    if card.get("card") != 1 or card.get("kind") != "detection" or card["output"].get("layout") != "yolov5":
        raise SystemExit('dettrain: %s: card must be 1, kind "detection", output.layout "yolov5"' % path)
    if card.get("sha256") != sha256_of(model_path):
        raise SystemExit("dettrain: %s: sha256 does not match %s" % (path, model_path))
    if card["input"].get("layout") != "nchw":
        raise SystemExit("dettrain: %s: input.layout must be nchw" % path)
    return card
