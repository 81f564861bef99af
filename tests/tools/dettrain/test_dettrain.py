#!/usr/bin/python3
"""Tests of tools/dettrain: AP (eq. 8) and matching on hand-made cases, the decoder against the
test detector's reference detections, truth boxes from an instance map, the bunch scoring on
hand-made bunches, the committed demo model against its card, and a short training run on a
hand-made replay folder through export and card.

  /usr/bin/python3 tests/tools/dettrain/test_dettrain.py [TestClass ...]
Exit 77 (skipped) when a test class needs torch or onnx and they are not installed.
"""
import json
import os
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", ".."))
TOOL = os.path.join(ROOT, "tools", "dettrain")
sys.path.insert(0, TOOL)

import cv2  # noqa: E402
import numpy as np  # noqa: E402

import boxes  # noqa: E402
import detcard  # noqa: E402
import survey  # noqa: E402


class AveragePrecisionTest(unittest.TestCase):
    def test_perfect_detections_give_ap_one(self):
        truth = np.array([[0, 0, 10, 10], [20, 0, 30, 10], [40, 40, 50, 52]], float)
        det = np.c_[truth, [0.9, 0.8, 0.7], np.zeros(3)]
        s, tp, n = boxes.match_frame(det, truth, np.zeros((0, 4)))
        self.assertEqual(list(tp), [True] * 3)
        self.assertAlmostEqual(boxes.average_precision(s, tp, n), 1.0)
        self.assertEqual(boxes.precision_recall_at(s, tp, n, 0.25), (1.0, 1.0, 3, 0))

    def test_known_ranking_gives_the_all_point_interpolated_area(self):
        # 4 truth fruits; ranked hits T F T F T: precision 1, 1/2, 2/3, 1/2, 3/5 at recall
        # 1/4, 1/4, 1/2, 1/2, 3/4. Envelope: 1 up to 1/4, 2/3 up to 1/2, 3/5 up to 3/4, 0 beyond.
        scores = np.array([0.9, 0.8, 0.7, 0.6, 0.5])
        tp = np.array([True, False, True, False, True])
        want = 0.25 * 1.0 + 0.25 * (2.0 / 3.0) + 0.25 * 0.6
        self.assertAlmostEqual(boxes.average_precision(scores, tp, 4), want)
        # Pooling order does not matter: the curve sorts by score.
        perm = [3, 0, 4, 2, 1]
        self.assertAlmostEqual(boxes.average_precision(scores[perm], tp[perm], 4), want)
        p, r, ntp, nfp = boxes.precision_recall_at(scores, tp, 4, 0.65)
        self.assertEqual((ntp, nfp), (2, 1))  # scores 0.9, 0.8, 0.7
        self.assertAlmostEqual(p, 2.0 / 3.0)
        self.assertAlmostEqual(r, 0.5)

    def test_no_detections_and_no_truth(self):
        self.assertEqual(boxes.average_precision(np.zeros(0), np.zeros(0, bool), 5), 0.0)
        self.assertEqual(boxes.average_precision(np.array([0.5]), np.array([False]), 0), 0.0)

    def test_matching_takes_each_truth_once_at_iou_half_and_drops_ignored(self):
        truth = np.array([[0, 0, 10, 10]], float)
        ignored = np.array([[100, 100, 104, 104]], float)
        det = np.array([[0, 0, 10, 10, 0.9, 0],     # hit
                        [0, 0, 10, 9, 0.8, 0],      # duplicate of a taken fruit: false positive
                        [0, 0, 10, 4.9, 0.7, 0],    # IoU 0.49 with the truth: false positive
                        [100, 100, 104, 104, 0.6, 0],  # an ignored fruit: neither
                        [60, 60, 70, 70, 0.5, 0]])  # nothing there: false positive
        s, tp, n = boxes.match_frame(det, truth, ignored)
        self.assertEqual(n, 1)
        np.testing.assert_array_equal(s, [0.9, 0.8, 0.7, 0.5])
        np.testing.assert_array_equal(tp, [True, False, False, False])


class DecodeTest(unittest.TestCase):
    """boxes.decode is the firmware's decoder (yolo_decoder.cpp) in numpy: on the test detector's
    PyTorch output it gives the detections tools/detfixture wrote for the C++ decoder's test."""

    def test_decodes_the_test_detectors_output_to_its_reference_detections(self):
        data = os.path.join(ROOT, "tests", "data", "detection")
        rows = np.fromfile(os.path.join(data, "tiny_det_output.f32"), "<f4").reshape(240, 6)
        want = np.loadtxt(os.path.join(data, "tiny_det_expected.txt"), comments="#").reshape(-1, 6)
        card = detcard.card_dict(rows=240, width=64, height=64)
        got = boxes.decode(rows, 64, 64, card)  # 64x64 letterboxed into 64x64: identity mapping
        self.assertEqual(got.shape, want.shape)
        # The reference is in input pixels before clipping; decode clips to the image as the firmware.
        np.testing.assert_allclose(got[:, :4], np.clip(want[:, :4], 0, 64), atol=1e-4)
        np.testing.assert_allclose(got[:, 4], want[:, 4], atol=1e-6)

    def test_thresholds_nms_and_letterbox_mapping(self):
        card = detcard.card_dict(rows=4, width=64, height=48)  # 128x72 colour -> 64x36 at top 6
        rows = np.array([[20, 20, 10, 10, 0.9, 0.9],    # kept
                         [21, 20, 10, 10, 0.8, 0.9],    # IoU 0.82 with the first: suppressed
                         [40, 30, 8, 8, 0.3, 0.8],      # score 0.24 <= 0.25: dropped
                         [40, 10, 8, 4, 0.6, 0.5]], np.float32)  # score 0.3: kept
        got = boxes.decode(rows, 128, 72, card)
        self.assertEqual(len(got), 2)
        np.testing.assert_allclose(got[0, :4], [30, 18, 50, 38])  # ((x - 0) * 2, (y - 6) * 2)
        np.testing.assert_allclose(got[1, :4], [72, 4, 88, 12], atol=1e-5)
        self.assertAlmostEqual(got[1, 4], 0.3, places=6)
        self.assertEqual(boxes.placement(1280, 720, 512, 288, True), (512, 288, 0, 0))


class TruthBoxesTest(unittest.TestCase):
    def test_boxes_of_visible_fruits_and_the_ignored_ones(self):
        inst = np.zeros((20, 30), np.uint16)
        inst[2:6, 3:9] = 7        # fruit 7: 24 px
        inst[10:12, 20:21] = 7    # and a piece seen through a gap
        inst[15:17, 1:3] = 8      # fruit 8: 4 px, under the floor
        inst[0:20, 29] = 2        # a branch
        truth = {"objects": [{"id": 2, "kind": "branch", "visible_px": 20},
                             {"id": 7, "kind": "fruit", "visible_px": 26},
                             {"id": 8, "kind": "fruit", "visible_px": 4},
                             {"id": 9, "kind": "fruit", "visible_px": 0}]}
        keep, ignore = boxes.fruit_boxes(truth, inst, floor=10)
        np.testing.assert_array_equal(keep, [[3, 2, 21, 12]])
        np.testing.assert_array_equal(ignore, [[1, 15, 3, 17]])


def bunch(ident, fruits):
    return {"id": ident, "kind": "bunch", "fruits": [f["id"] for f in fruits],
            "box_min_mm": list(np.min([np.subtract(f["centre_mm"], f["radius_mm"]) for f in fruits], 0)),
            "box_max_mm": list(np.max([np.add(f["centre_mm"], f["radius_mm"]) for f in fruits], 0)),
            "approach_mm": [0.0, 0.0, 900.0]}


def fruit(ident, x, y, z, r=15.0, visible=300):
    return {"id": ident, "kind": "fruit", "centre_mm": [x, y, z], "radius_mm": r, "visible_px": visible}


class SurveyScoreTest(unittest.TestCase):
    """Three truth bunches (depth frame, colour frame 15 mm along x): A and B 8 mm apart, C far.
    The prediction separates A from C but merges A and B."""

    def setUp(self):
        a = [fruit(1, 0, 0, 1000), fruit(2, 30, 0, 1000), fruit(3, 0, 30, 1000)]
        b = [fruit(4, 68, 0, 1000), fruit(5, 98, 0, 1000), fruit(6, 68, 30, 1000)]  # surfaces 8 mm from A
        c = [fruit(7, 400, 0, 1000), fruit(8, 430, 0, 1000), fruit(9, 400, 30, 1000, visible=50)]
        self.truth = {"objects": a + b + c + [bunch(20, a), bunch(21, b), bunch(22, c)]}
        self.rot = np.eye(3)
        self.t = np.array([15.0, 0.0, 0.0])

    def test_gap_findable_and_frames(self):
        tb = survey.truth_bunches(self.truth, self.rot, self.t, floor=100)
        self.assertEqual([t["findable"] for t in tb], [True, True, False])  # C has 2 visible fruits
        self.assertAlmostEqual(survey.surface_gap(tb[0], tb[1]), 8.0)
        np.testing.assert_allclose(tb[0]["lo"], [0, -15, 985])  # x: -15 + 15
        self.assertEqual(survey.gap_bin(-2.0), 0)
        self.assertEqual(survey.gap_bin(8.0), 1)
        self.assertEqual(survey.gap_bin(40.0), 4)
        with self.assertRaises(ValueError):
            survey.gap_bin(survey.NEIGHBOUR_GAP_MM)

    def test_merged_pair_is_not_separated_and_counts_are_scored(self):
        tb = survey.truth_bunches(self.truth, self.rot, self.t, floor=100)
        merged = {"box_min_mm": [0, -15, 985], "box_max_mm": [128, 45, 1015], "fruit_count": 6,
                  "approach_mm": [64, -15, 885]}
        far = {"box_min_mm": [400, -15, 985], "box_max_mm": [460, 45, 1015], "fruit_count": 3}
        stray = {"box_min_mm": [0, 500, 985], "box_max_mm": [20, 520, 1015], "fruit_count": 3}
        s = survey.SurveyScore()
        s.add_frame([merged, far, stray], tb, share=0.5)
        # merged holds all of A's and B's fruits: it takes one of them; far holds C's visible
        # fruits (C is not findable: ignored); stray holds nothing.
        self.assertEqual((s.tp, s.fp, s.ignored, s.truth, s.unfindable), (1, 1, 1, 2, 1))
        self.assertEqual(s.count_err, [3])
        self.assertEqual(s.pairs[1], [0, 1, 1])  # A-B, 8 mm: merged
        s2 = survey.SurveyScore()
        left = {"box_min_mm": [0, -15, 985], "box_max_mm": [60, 45, 1015], "fruit_count": 3}
        right = {"box_min_mm": [68, -15, 985], "box_max_mm": [128, 45, 1015], "fruit_count": 3}
        s2.add_frame([left, right], tb, share=0.5)
        self.assertEqual((s2.tp, s2.fp), (2, 0))
        self.assertEqual(s2.pairs[1], [1, 0, 1])
        s3 = survey.SurveyScore()
        s3.add_frame([left], tb, share=0.5)  # B not found at all: missed, not merged
        self.assertEqual(s3.pairs[1], [0, 0, 1])
        self.assertEqual(s2.count_err, [0, 0])
        self.assertEqual(s2.centre_err, [0.0, 0.0])


class CommittedModelTest(unittest.TestCase):
    """models/det/demo-det.onnx against its card: sha256, OpenCV dnn's output shape, size."""

    def test_card_matches_the_model(self):
        model = os.path.join(ROOT, "models", "det", "demo-det.onnx")
        card = detcard.read_card(model)  # checks the sha256
        self.assertLess(os.path.getsize(model), 1 << 20)
        self.assertEqual(card["output"]["classes"], ["litchi"])
        inp = card["input"]
        net = cv2.dnn.readNetFromONNX(model)
        net.setInput(np.zeros((1, 3, inp["height"], inp["width"]), np.float32))
        out = net.forward()
        self.assertEqual(out.shape, (1, card["output"]["rows"], 6))
        self.assertTrue(np.isfinite(out).all())
        self.assertTrue(((out[0, :, 4:] >= 0) & (out[0, :, 4:] <= 1)).all())  # sigmoids applied


def write_disc_folder(folder, frames, floor, w=320, h=180):
    """A replay folder of red discs (fruits) on green, with instances.png and truth.json; returns
    the number of fruits with >= floor visible px."""
    os.makedirs(os.path.join(folder, "frames"))
    rng = np.random.default_rng(5)
    entries = []
    count = 0
    for i in range(frames):
        img = np.zeros((h, w, 3), np.uint8)
        img[:] = (40, 90, 35)
        inst = np.zeros((h, w), np.uint16)
        objects = []
        for k in range(12):
            cx, cy, r = int(rng.integers(15, w - 15)), int(rng.integers(15, h - 15)), int(rng.integers(5, 10))
            cv2.circle(img, (cx, cy), r, (180, 35, 45), -1)
            cv2.circle(inst, (cx, cy), r, 10 + k, -1)
        for k in range(12):
            objects.append({"id": 10 + k, "kind": "fruit", "centre_mm": [0, 0, 1000], "radius_mm": 15.0,
                            "visible_px": int((inst == 10 + k).sum())})
            count += objects[-1]["visible_px"] >= floor
        stem = "frames/%06d" % i
        cv2.imwrite(os.path.join(folder, stem + ".colour.png"), img[:, :, ::-1])
        cv2.imwrite(os.path.join(folder, stem + ".instances.png"), inst)
        with open(os.path.join(folder, stem + ".truth.json"), "w") as f:
            json.dump({"frame": i, "objects": objects}, f)
        entries.append({"index": i, "t_us": 0, "colour": stem + ".colour.png", "instances": stem + ".instances.png",
                        "truth": stem + ".truth.json"})
    with open(os.path.join(folder, "manifest.json"), "w") as f:
        json.dump({"format": "pickline-replay", "version": 1, "frames": entries}, f)
    return count


class TrainSmokeTest(unittest.TestCase):
    """Two short epochs on a hand-made folder, then export, the OpenCV-dnn check, the card, and
    the scorer on the result (this checks the path, not the model)."""

    def test_trains_exports_writes_the_card_and_scores(self):
        try:
            import onnx  # noqa: F401
            import torch  # noqa: F401
        except ImportError:
            sys.exit(77)
        with tempfile.TemporaryDirectory() as d:
            folder = os.path.join(d, "discs")
            fruits = write_disc_folder(folder, 3, 20)
            model = os.path.join(d, "m.onnx")
            cmd = [sys.executable, os.path.join(TOOL, "dettrain.py"), "train", "--train", folder, "--out", model,
                   "--width", "160", "--height", "96", "--crop", "64", "--epochs", "2", "--steps-per-epoch", "2",
                   "--batch", "2", "--floor", "20"]
            run = subprocess.run(cmd, capture_output=True, text=True)
            self.assertEqual(run.returncode, 0, run.stdout + run.stderr)
            self.assertIn("OpenCV dnn against PyTorch", run.stdout)
            card = detcard.read_card(model)
            self.assertEqual(card["output"]["rows"], 40 * 24)
            self.assertEqual((card["input"]["width"], card["input"]["height"]), (160, 96))
            run = subprocess.run([sys.executable, os.path.join(TOOL, "dettrain.py"), "score", "--model", model,
                                  "--floor", "20", folder], capture_output=True, text=True)
            self.assertEqual(run.returncode, 0, run.stdout + run.stderr)
            self.assertIn("3 frames, %d truth fruits (visible px >= 20)" % fruits, run.stdout)


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0]] + sys.argv[1:])
