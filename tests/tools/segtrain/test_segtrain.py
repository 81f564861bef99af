#!/usr/bin/python3
"""Tests of tools/segtrain: LabelMe rasterisation (hand-made shapes with known pixels, and a
LabelMe folder made from a generated frame's truth), the truth-to-class mapping and the class
fractions, the committed demo model against its card and fixture, and a short training run from
a LabelMe folder through export, card and fixture.

  /usr/bin/python3 tests/tools/segtrain/test_segtrain.py [TestClass ...]
Exit 77 (skipped) when a test class needs torch or onnx and they are not installed.
"""
import json
import os
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", ".."))
TOOL = os.path.join(ROOT, "tools", "segtrain")
sys.path.insert(0, TOOL)

import cv2  # noqa: E402
import numpy as np  # noqa: E402

import card as model_card  # noqa: E402
import labelme  # noqa: E402
import samples  # noqa: E402
from classes import CLASSES, three_classes  # noqa: E402

MAP = labelme.parse_class_map("litchi=fruit,branch=twig,leaf=background")


def write_labelme(folder, stem, image_bgr, shapes):
    cv2.imwrite(os.path.join(folder, stem + ".png"), image_bgr)
    doc = {"version": "5.2.1", "flags": {}, "shapes": shapes, "imagePath": stem + ".png",
           "imageData": None, "imageHeight": image_bgr.shape[0], "imageWidth": image_bgr.shape[1]}
    path = os.path.join(folder, stem + ".json")
    with open(path, "w") as f:
        json.dump(doc, f)
    return path


def polygon(label, points, kind="polygon"):
    return {"label": label, "points": [[float(x), float(y)] for x, y in points], "group_id": None,
            "shape_type": kind, "flags": {}}


def shapes_from_truth(labels):
    """LabelMe shapes tracing a three-class map: each fruit and twig region's outer boundary as a
    polygon of its boundary pixel centres, then its holes as leaf polygons, fruit before twig."""
    shapes = []
    for cls, name in ((1, "litchi"), (2, "branch")):
        mask = (labels == cls).astype(np.uint8)
        contours, hierarchy = cv2.findContours(mask, cv2.RETR_CCOMP, cv2.CHAIN_APPROX_NONE)
        outer = [c for c, h in zip(contours, hierarchy[0]) if h[3] < 0]
        holes = [c for c, h in zip(contours, hierarchy[0]) if h[3] >= 0]
        for c in outer:
            pts = c[:, 0, :]
            if len(pts) < 3:  # a one- or two-pixel region: its pixels as a tiny square
                x, y = pts.min(0)
                x1, y1 = pts.max(0)
                shapes.append(polygon(name, [(x - 0.4, y - 0.4), (x1 + 0.4, y1 + 0.4)], "rectangle"))
            else:
                shapes.append(polygon(name, pts))
        # A hole's contour runs through the region's own pixels around it: shrink it to the
        # hole by painting only holes big enough to have an inside.
        for c in holes:
            if len(c) >= 8:
                hole = np.zeros_like(mask)
                cv2.fillPoly(hole, [c], 1)
                inside = hole & (1 - mask)
                inner, _ = cv2.findContours(inside, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE)
                shapes.extend(polygon("leaf", i[:, 0, :]) for i in inner if len(i) >= 3)
    return shapes


class LabelMeShapesTest(unittest.TestCase):
    def test_rectangle_polygon_and_circle_cover_known_pixels(self):
        doc = {"shapes": [polygon("litchi", [(1, 1), (6, 1), (6, 4), (1, 4)]),
                          polygon("branch", [(3, 0), (4, 5)], "rectangle"),
                          polygon("litchi", [(12, 5), (14, 5)], "circle")]}
        got = labelme.rasterise(doc, 16, 8, MAP, "hand.json")
        want = np.zeros((8, 16), np.uint8)
        want[1:5, 1:7] = 1  # pixel centres 1..6 x 1..4, boundary included
        want[0:6, 3:5] = 2  # the later rectangle covers the polygon
        yy, xx = np.mgrid[0:8, 0:16]
        want[(xx - 12) ** 2 + (yy - 5) ** 2 <= 4] = 1
        np.testing.assert_array_equal(got, want)

    def test_shape_type_absent_is_a_polygon(self):
        shape = polygon("branch", [(0, 0), (3, 0), (3, 2), (0, 2)])
        del shape["shape_type"]
        got = labelme.rasterise({"shapes": [shape]}, 5, 4, MAP, "x.json")
        self.assertEqual(int((got == 2).sum()), 12)

    def test_unmapped_label_names_file_and_shape(self):
        doc = {"shapes": [polygon("litchi", [(0, 0), (2, 0), (2, 2)]), polygon("trunk", [(0, 0), (2, 0), (2, 2)])]}
        with self.assertRaisesRegex(labelme.AnnotationError, r"a\.json: shapes\[1\]: label 'trunk' is not in the class map"):
            labelme.rasterise(doc, 4, 4, MAP, "a.json")

    def test_unknown_shape_type_and_short_polygon_are_errors(self):
        with self.assertRaisesRegex(labelme.AnnotationError, "shape_type 'linestrip'"):
            labelme.rasterise({"shapes": [polygon("branch", [(0, 0), (3, 3)], "linestrip")]}, 4, 4, MAP, "b.json")
        with self.assertRaisesRegex(labelme.AnnotationError, "at least 3 points, has 2"):
            labelme.rasterise({"shapes": [polygon("branch", [(0, 0), (3, 3)])]}, 4, 4, MAP, "b.json")

    def test_class_map_refuses_unknown_classes(self):
        with self.assertRaisesRegex(labelme.AnnotationError, "'x' maps to 'stem', not one of background, fruit, twig"):
            labelme.parse_class_map("x=stem")
        with self.assertRaisesRegex(labelme.AnnotationError, "is not LABEL=CLASS"):
            labelme.parse_class_map("litchi")

    def test_image_size_must_match_the_json(self):
        with tempfile.TemporaryDirectory() as d:
            path = write_labelme(d, "f", np.zeros((6, 9, 3), np.uint8), [])
            with open(path) as f:
                doc = json.load(f)
            doc["imageWidth"] = 10
            with open(path, "w") as f:
                json.dump(doc, f)
            with self.assertRaisesRegex(labelme.AnnotationError, "imageWidth is 10, the image has 9"):
                labelme.read_annotation(path, MAP)


class LabelMeFromGeneratedFrameTest(unittest.TestCase):
    """A LabelMe folder traced from frame 0 of the committed litchi scene rasterises back to
    that frame's three-class truth."""

    def test_traced_polygons_rasterise_to_the_truth(self):
        scene = os.path.join(ROOT, "scenes", "litchi-kinect-v2")
        name, colour, truth = next(samples.replay_frames(scene))
        with tempfile.TemporaryDirectory() as d:
            folder = os.path.join(d, "labelme")
            os.makedirs(folder)
            write_labelme(folder, "frame0", colour[:, :, ::-1], shapes_from_truth(truth))
            frames = list(samples.labelme_frames(folder, MAP))
            self.assertEqual(len(frames), 1)
            _, got_colour, got = frames[0]
            np.testing.assert_array_equal(got_colour, colour)
            conf = samples.confusion(truth, got)
            iou = samples.ious(conf)
            for c, name in enumerate(CLASSES):
                self.assertGreater(iou[c], 0.99, "%s IoU %.4f" % (name, iou[c]))
            # The tool's rasterise command writes the same map.
            out = os.path.join(d, "out")
            subprocess.run([sys.executable, os.path.join(TOOL, "train.py"), "rasterise", "--labelme", folder,
                            "--class-map", "litchi=fruit,branch=twig,leaf=background", "--out", out],
                           check=True, stdout=subprocess.DEVNULL)
            np.testing.assert_array_equal(cv2.imread(os.path.join(out, "frame0.labels.png"), cv2.IMREAD_UNCHANGED), got)


class ClassesTest(unittest.TestCase):
    def test_truth_values_map_to_three_classes(self):
        truth = np.array([[0, 1, 2, 3, 4, 5, 9]], np.uint8)
        np.testing.assert_array_equal(three_classes(truth), [[0, 1, 2, 0, 0, 0, 0]])
        self.assertEqual(CLASSES, ("background", "fruit", "twig"))

    def test_a_twig_thinner_than_an_output_pixel_is_a_fraction(self):
        labels = np.zeros((12, 12), np.uint8)
        labels[:, 4] = 2  # one colour pixel wide; output pixels cover 6 x 6
        fr = samples.class_fractions(labels, 2, 2)
        np.testing.assert_allclose(fr[2], [[1 / 6, 0], [1 / 6, 0]], atol=1e-6)
        np.testing.assert_allclose(fr.sum(0), 1.0, atol=1e-6)

    def test_iou_of_a_known_confusion(self):
        conf = np.array([[8, 1, 1], [0, 4, 0], [2, 0, 0]])
        np.testing.assert_allclose(samples.ious(conf)[:2], [8 / 12, 4 / 5])
        self.assertEqual(samples.ious(conf)[2], 0.0)


class CommittedModelTest(unittest.TestCase):
    """models/seg/demo-seg.onnx against its card and the C++ test's fixture."""

    def test_card_matches_the_model_and_dnn_matches_the_fixture(self):
        model = os.path.join(ROOT, "models", "seg", "demo-seg.onnx")
        card = model_card.read_card(model)  # checks the sha256
        inp, out = card["input"], card["output"]
        self.assertEqual(out["classes"], list(CLASSES))
        fixture = os.path.join(ROOT, "tests", "data", "segmentation", "demo-seg-fixture")
        image = cv2.imread(os.path.join(fixture, "input.png"), cv2.IMREAD_COLOR)[:, :, ::-1]
        self.assertEqual(image.shape[:2], (inp["height"], inp["width"]))
        with open(os.path.join(fixture, "logits.txt")) as f:
            header = f.read().split()
        self.assertEqual(header[:3], ["float32", "little-endian", "nchw"])
        shape = tuple(int(v) for v in header[3:])
        self.assertEqual(shape, (1, len(CLASSES), out["height"], out["width"]))
        want = np.fromfile(os.path.join(fixture, "logits.f32"), "<f4").reshape(shape)
        cv2.setNumThreads(1)
        net = cv2.dnn.readNetFromONNX(model)
        x = image.astype(np.float32) * np.float32(inp["scale"])
        x = (x - np.asarray(inp["mean"], np.float32)) / np.asarray(inp["std"], np.float32)
        net.setInput(np.ascontiguousarray(x.transpose(2, 0, 1)[None]))
        got = net.forward()
        self.assertEqual(got.shape, shape)
        self.assertLess(float(np.max(np.abs(got - want))), 1e-4)
        # The fixture is not degenerate: every class wins somewhere.
        self.assertEqual(set(np.unique(np.argmax(want[0], 0))), set(range(len(CLASSES))))


class TrainFromLabelMeTest(unittest.TestCase):
    """Two steps of training from a LabelMe folder, then export, the OpenCV-dnn check, card and
    fixture (tiny sizes: this checks the path, not the model), and the same again from scratch."""

    def test_trains_exports_and_writes_card_and_fixture(self):
        scene = os.path.join(ROOT, "scenes", "litchi-kinect-v2")
        with tempfile.TemporaryDirectory() as d:
            folder = os.path.join(d, "labelme")
            os.makedirs(folder)
            for i, (_, colour, truth) in enumerate(samples.replay_frames(scene)):
                small = cv2.resize(colour, (192, 108), interpolation=cv2.INTER_AREA)
                small_truth = cv2.resize(truth, (192, 108), interpolation=cv2.INTER_NEAREST)
                write_labelme(folder, "f%d" % i, small[:, :, ::-1], shapes_from_truth(small_truth))
            model = os.path.join(d, "m.onnx")
            fixture = os.path.join(d, "fixture")
            cmd = [sys.executable, os.path.join(TOOL, "train.py"), "train", "--labelme", folder,
                   "--class-map", "litchi=fruit,branch=twig,leaf=background", "--out", model,
                   "--fixture", fixture, "--checkpoint", os.path.join(d, "m.ckpt"), "--width", "64",
                   "--height", "48", "--crop", "32", "--batch", "2", "--epochs", "1", "--steps-per-epoch", "2"]
            run = subprocess.run(cmd, capture_output=True, text=True)
            self.assertEqual(run.returncode, 0, run.stdout + run.stderr)
            self.assertIn("3 frames; LabelMe folders", open(model_card.card_path(model)).read())
            card = model_card.read_card(model)
            self.assertEqual((card["input"]["width"], card["input"]["height"]), (64, 48))
            self.assertEqual(open(os.path.join(fixture, "logits.txt")).read(), "float32 little-endian nchw 1 3 48 64\n")
            self.assertEqual(os.path.getsize(os.path.join(fixture, "logits.f32")), 4 * 3 * 48 * 64)
            # The checkpoint resumes only its own command line.
            run = subprocess.run(cmd[:-1] + ["3"], capture_output=True, text=True)
            self.assertNotEqual(run.returncode, 0)
            self.assertIn("was written by another command line", run.stderr + run.stdout)
            # The same command from scratch gives the same model, byte for byte (fixed seeds, one thread).
            again = os.path.join(d, "again.onnx")
            run = subprocess.run(cmd[:cmd.index("--out") + 1] + [again] + cmd[cmd.index("--width"):],
                                 capture_output=True, text=True)
            self.assertEqual(run.returncode, 0, run.stdout + run.stderr)
            self.assertEqual(model_card.sha256_of(again), model_card.sha256_of(model))


if __name__ == "__main__":
    names = [a for a in sys.argv[1:] if not a.startswith("-")]
    if any(n.startswith("TrainFromLabelMe") for n in names):
        try:
            import torch  # noqa: F401
            import onnx  # noqa: F401
        except ImportError:
            print("torch or onnx (python3-torch, python3-onnx) missing: skipped")
            sys.exit(77)
    unittest.main()
