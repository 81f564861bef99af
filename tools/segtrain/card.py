"""The model card beside a segmentation model (models/seg/README.md, format version 1)."""
import hashlib
import os

try:
    import tomllib
except ImportError:  # Python < 3.11
    tomllib = None

from classes import CLASSES

SCALE = 1.0 / 255.0
MEAN = (0.485, 0.456, 0.406)
STD = (0.229, 0.224, 0.225)


def sha256_of(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def card_path(model_path):
    root, _ = os.path.splitext(model_path)
    return root + ".card.toml"


def _string(s):
    return '"%s"' % s.replace("\\", "\\\\").replace('"', '\\"')


def _floats(values):
    return "[" + ", ".join(repr(float(v)) for v in values) + "]"


def write_card_sections(model_path, kind, input_lines, output_lines, provenance):
    """Writes NAME.card.toml beside NAME.onnx (card format 1, docs/models.md): the header with the
    model's sha256, then [input] and [output] as the given "key = value" lines, then
    [provenance] from a dict of trained_on, command, seed. Returns the card's path."""
    lines = ["card = 1", "kind = %s" % _string(kind),
             "model = %s" % _string(os.path.basename(model_path)),
             "sha256 = %s" % _string(sha256_of(model_path)), "", "[input]"]
    lines += list(input_lines) + ["", "[output]"] + list(output_lines)
    lines += ["", "[provenance]",
              "trained_on = %s" % _string(provenance["trained_on"]),
              "command = %s" % _string(provenance["command"]),
              "seed = %d" % provenance["seed"]]
    path = card_path(model_path)
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
    return path


def write_card(model_path, width, height, out_width, out_height, provenance):
    """Writes NAME.card.toml beside NAME.onnx; provenance: dict of trained_on, command, seed."""
    inputs = [
        "width = %d" % width,
        "height = %d" % height,
        'channel_order = "rgb"',
        "scale = %r" % SCALE,
        "mean = %s" % _floats(MEAN),
        "std = %s" % _floats(STD),
        'resize = "area"',
        'layout = "nchw"',
    ]
    outputs = [
        'layout = "nchw"',
        "width = %d" % out_width,
        "height = %d" % out_height,
        "classes = [%s]" % ", ".join(_string(c) for c in CLASSES),
        'decision = "argmax"',
    ]
    return write_card_sections(model_path, "segmentation", inputs, outputs, provenance)


def read_card(model_path):
    """The card of a model as a dict; raises SystemExit naming the file when it does not match
    the model or the classes this tool trains."""
    path = card_path(model_path)
    if tomllib is None:
        raise SystemExit("segtrain: reading %s needs Python 3.11 (tomllib)" % path)
    with open(path, "rb") as f:
        card = tomllib.load(f)
    if card.get("card") != 1 or card.get("kind") != "segmentation":
        raise SystemExit("segtrain: %s: card must be 1 and kind \"segmentation\"" % path)
    if card.get("sha256") != sha256_of(model_path):
        raise SystemExit("segtrain: %s: sha256 does not match %s" % (path, model_path))
    if card["input"].get("channel_order") != "rgb" or card["input"].get("resize") != "area":
        raise SystemExit("segtrain: %s: this tool reads rgb input with area resize only" % path)
    return card
